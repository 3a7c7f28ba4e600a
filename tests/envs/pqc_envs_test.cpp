// SL-PQC and Cliffwalk-PQC: margin filtering, rewards from the labelling function,
// the Cliffwalk path, horizons and seeding.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pqrl/envs/cliffwalk_pqc.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/envs/sl_pqc.hpp"

namespace {

using pqrl::envs::CliffwalkPqc;
using pqrl::envs::SlPqc;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
constexpr double two_pi = 2 * std::numbers::pi;

TEST(SlPqc, EmitsOnlyStatesAboveTheMargin) {
  for (double margin : {0.1, 0.25}) {
    SlPqc env(0, margin);
    Eigen::VectorXd obs = env.reset(1);
    for (int t = 0; t < 2000; ++t) {
      ASSERT_GE(obs[0], 0.0);
      ASSERT_LT(obs[0], two_pi);
      ASSERT_GE(obs[1], 0.0);
      ASSERT_LT(obs[1], two_pi);
      ASSERT_GE(env.labeller().margin_of(obs[0], obs[1]), margin);
      obs = env.step(0).observation;
    }
  }
}

TEST(SlPqc, TheFilterRemovesStatesThatUniformDrawsWouldShow) {
  // With margin 0 every uniform draw is shown, and a fraction of them lie below 0.1:
  // exactly the states the default margin removes.
  SlPqc unfiltered(0, 0.0);
  Eigen::VectorXd obs = unfiltered.reset(2);
  int below = 0;
  double sum0 = 0, sum1 = 0;
  constexpr int n = 4000;
  for (int t = 0; t < n; ++t) {
    if (unfiltered.labeller().margin_of(obs[0], obs[1]) < 0.1) ++below;
    sum0 += obs[0];
    sum1 += obs[1];
    obs = unfiltered.step(1).observation;
  }
  EXPECT_GT(below, 0);
  EXPECT_LT(below, n);
  // Unfiltered states are uniform on [0, 2π)²: the mean is within 4 standard errors
  // (2π/√12/√n ≈ 0.029) of π.
  EXPECT_NEAR(sum0 / n, std::numbers::pi, 4 * two_pi / std::sqrt(12.0 * n));
  EXPECT_NEAR(sum1 / n, std::numbers::pi, 4 * two_pi / std::sqrt(12.0 * n));
}

TEST(SlPqc, RewardIsPlusOneForTheLabelAndMinusOneOtherwise) {
  SlPqc env(3);
  Eigen::VectorXd obs = env.reset(4);
  int zeros = 0;
  for (int t = 0; t < 200; ++t) {
    const int label = env.labeller().label(obs[0], obs[1]);
    zeros += label == 0;
    auto wrong = env.clone();
    const auto r = env.step(label);
    const auto w = wrong->step(1 - label);
    EXPECT_EQ(r.reward, 1.0);
    EXPECT_EQ(w.reward, -1.0);
    EXPECT_EQ(r.observation, w.observation);  // the next state does not depend on the answer
    EXPECT_FALSE(r.terminated);
    obs = r.observation;
  }
  EXPECT_GT(zeros, 0);  // both labels occur: the task is not trivial
  EXPECT_LT(zeros, 200);
}

TEST(SlPqc, HorizonIs20) {
  auto env = pqrl::envs::make("SL-PQC");
  env->reset(0);
  for (int t = 1; t < 20; ++t) ASSERT_FALSE(env->step(0).done());
  const auto last = env->step(0);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_THROW(env->step(0), std::logic_error);
}

TEST(SlPqc, SeedsFixTheStreamAndThePqcSeparately) {
  SlPqc a(0), b(0), other_pqc(1);
  EXPECT_EQ(a.reset(7), b.reset(7));
  EXPECT_EQ(a.step(0).observation, b.step(0).observation);
  EXPECT_NE(a.reset(7), a.reset(8));
  EXPECT_NE(a.labeller().phi(), other_pqc.labeller().phi());
  EXPECT_EQ(a.labeller().phi(), pqrl::envs::PqcLabeller::from_seed(0).phi());
  // reset() continues the stream of the last reset(seed).
  const Eigen::VectorXd first = a.reset(9);
  const Eigen::VectorXd second = a.reset();
  EXPECT_NE(first, second);
  EXPECT_EQ(b.reset(9), first);
  EXPECT_EQ(b.reset(), second);
}

TEST(SlPqc, ErrorsNameTheValue) {
  EXPECT_THAT([] { SlPqc(0, 0.7); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("SL-PQC: margin 0.7")));
  SlPqc env;
  EXPECT_THAT([&] { env.step(0); }, ThrowsMessage<std::logic_error>(HasSubstr("SL-PQC")));
  env.reset(0);
  EXPECT_THAT([&] { env.step(2); },
              ThrowsMessage<std::out_of_range>(HasSubstr("SL-PQC: action 2 outside [0, 2)")));
  EXPECT_THROW(env.set_state(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_EQ(env.set_state(Eigen::Vector2d(1.0, 2.0)), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(env.step(env.labeller().label(1.0, 2.0)).reward, 1.0);
}

TEST(CliffwalkPqc, PathIsSeededMarginFilteredAndLabelled) {
  const CliffwalkPqc env(5, 0.15);
  ASSERT_EQ(env.path().size(), 20u);
  pqrl::Rng rng(pqrl::derive_seed(5, 1));
  for (std::size_t i = 0; i < env.path().size(); ++i) {
    const Eigen::Vector2d s = env.path()[i];
    EXPECT_GE(env.labeller().margin_of(s[0], s[1]), 0.15);
    EXPECT_EQ(env.correct_actions()[i], env.labeller().label(s[0], s[1]));
    // The documented seed map: drawn in order from Rng(derive_seed(pqc_seed, 1)).
    EXPECT_EQ(s, pqrl::envs::draw_pqc_state(env.labeller(), 0.15, rng));
  }
  EXPECT_EQ(CliffwalkPqc(5, 0.15).path(), env.path());
  EXPECT_NE(CliffwalkPqc(6, 0.15).path(), env.path());
  EXPECT_EQ(CliffwalkPqc(5, 0.15, 7).path().size(), 7u);
}

TEST(CliffwalkPqc, CorrectActionsWalkThePathToTheEnd) {
  CliffwalkPqc env(2);
  EXPECT_EQ(env.reset(123), env.path()[0]);
  EXPECT_EQ(env.reset(456), env.path()[0]);  // nothing random: the seed is irrelevant
  double total = 0;
  for (int i = 0; i < 20; ++i) {
    const auto r = env.step(env.correct_actions()[static_cast<std::size_t>(i)]);
    total += r.reward;
    EXPECT_EQ(r.reward, 1.0);
    EXPECT_EQ(r.terminated, i == 19);
    EXPECT_EQ(r.observation, env.path()[static_cast<std::size_t>(std::min(i + 1, 19))]);
  }
  EXPECT_EQ(total, 20.0);
  EXPECT_THROW(env.step(0), std::logic_error);
}

TEST(CliffwalkPqc, AWrongActionFallsOffTheCliff) {
  CliffwalkPqc env(2);
  for (int k : {0, 7, 19}) {
    env.reset();
    for (int i = 0; i < k; ++i)
      ASSERT_EQ(env.step(env.correct_actions()[static_cast<std::size_t>(i)]).reward, 1.0);
    const auto r = env.step(1 - env.correct_actions()[static_cast<std::size_t>(k)]);
    EXPECT_EQ(r.reward, -1.0);
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.observation, env.path()[static_cast<std::size_t>(k)]);
    EXPECT_EQ(env.state()[0], k);
    EXPECT_THAT([&] { env.step(0); }, ThrowsMessage<std::logic_error>(HasSubstr("Cliffwalk-PQC")));
  }
}

TEST(CliffwalkPqc, RegistryHorizonIs20AndCoincidesWithThePathEnd) {
  pqrl::envs::EnvOptions options;
  options.pqc_seed = 4;
  auto env = pqrl::envs::make("Cliffwalk-PQC", options);
  const CliffwalkPqc same(4);
  env->reset(0);
  pqrl::envs::StepResult r;
  for (int i = 0; i < 20; ++i) r = env->step(same.correct_actions()[static_cast<std::size_t>(i)]);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.truncated);
}

TEST(CliffwalkPqc, SetStateStartsAtAPathIndex) {
  CliffwalkPqc env(1);
  EXPECT_EQ(env.set_state(Eigen::VectorXd::Constant(1, 3)), env.path()[3]);
  EXPECT_EQ(env.step(env.correct_actions()[3]).observation, env.path()[4]);
  EXPECT_THAT([&] { env.set_state(Eigen::VectorXd::Constant(1, 20)); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("path index 20 is not an integer in [0, 20)")));
  EXPECT_THROW(env.set_state(Eigen::VectorXd::Constant(1, 1.5)), std::invalid_argument);
  EXPECT_THAT([] { CliffwalkPqc(0, 0.1, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("path_length 0")));
}

}  // namespace
