#include "pqrl/envs/dlp/deterministic_dlp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/envs/dlp/dlp_test_groups.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::envs::action_of_label;
using pqrl::envs::DeterministicDlp;
using pqrl::envs::DeterministicDlpConfig;
using ::testing::HasSubstr;

TEST(DeterministicDlp, ChainShowsTrueLabelsAndCorrectTestActionReturnsToStart) {
  const pqrl::testing::SmallGroup G(503);
  const BigInt s(100);
  DeterministicDlp env(G.group, G.g, s, DeterministicDlpConfig{5});
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  const auto first = env.reset(42);
  auto obs = first;
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(env.position(), j);
    EXPECT_EQ(obs.label, truth.label(obs.x)) << "training state " << j;
    // Both actions move along the chain without reward.
    const auto step = env.step(j % 2);
    EXPECT_EQ(step.reward, 0.0);
    EXPECT_FALSE(step.done());
    obs = step.observation;
  }
  EXPECT_EQ(env.position(), 5);
  EXPECT_EQ(obs.label, 0) << "the test state shows no label";
  EXPECT_EQ(obs.x, env.test_point());
  const auto test = env.step(action_of_label(truth.label(obs.x)));
  EXPECT_EQ(test.reward, 1.0);
  EXPECT_TRUE(test.truncated);  // k + 1 steps
  EXPECT_FALSE(test.terminated);
  EXPECT_EQ(test.observation, first);
  EXPECT_THROW(env.step(0), std::logic_error);
  // Memory across episodes: the next episode starts where this one ended, at x_0.
  EXPECT_EQ(env.reset(), first);
}

TEST(DeterministicDlp, WrongTestActionLeadsToLimboForever) {
  const pqrl::testing::SmallGroup G(503);
  const BigInt s(7);
  DeterministicDlp env(G.group, G.g, s, DeterministicDlpConfig{3});
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  const auto first = env.reset(1);
  for (int j = 0; j < 3; ++j) env.step(0);
  const auto test = env.step(action_of_label(-truth.label(env.test_point())));
  EXPECT_EQ(test.reward, 0.0);
  EXPECT_TRUE(env.in_limbo());
  EXPECT_EQ(test.observation, (pqrl::envs::DlpObservation{BigInt(0), 0}));
  for (int episode = 0; episode < 3; ++episode) {
    const auto obs = env.reset();
    EXPECT_EQ(obs.x, 0) << "episode " << episode << " starts in limbo";
    for (int t = 0; t < 4; ++t) {
      const auto step = env.step(t % 2);
      EXPECT_EQ(step.reward, 0.0);
      EXPECT_EQ(step.truncated, t == 3);
    }
  }
  // A new instance (reset with a seed) starts at its x_0 again.
  EXPECT_EQ(env.reset(1), first);
  EXPECT_EQ(env.position(), 0);
}

TEST(DeterministicDlp, InstancesDependOnTheSeedOnly) {
  const auto G = pqrl::testing::smooth_group(512, 2);
  DeterministicDlp a(G.group, G.g, BigInt(3), DeterministicDlpConfig{4});
  DeterministicDlp b(G.group, G.g, BigInt(3), DeterministicDlpConfig{4});
  EXPECT_EQ(a.reset(10), b.reset(10));
  EXPECT_EQ(a.test_point(), b.test_point());
  EXPECT_NE(a.reset(11), b.reset(12));
  // Every shown point's log is in the record (for the simulation oracle only).
  const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(a, a.test_point());
  ASSERT_TRUE(y.has_value());
  EXPECT_EQ(G.group.pow(G.g, *y), a.test_point());
}

TEST(DeterministicDlp, BadInputsNameTheValue) {
  const pqrl::testing::SmallGroup G(23);
  try {
    DeterministicDlp(G.group, G.g, BigInt(1), DeterministicDlpConfig{0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("k 0"));
  }
  EXPECT_THROW(DeterministicDlp(G.group, G.g, BigInt(23)), std::invalid_argument);
  DeterministicDlp env(G.group, G.g, BigInt(1), DeterministicDlpConfig{2});
  EXPECT_THROW(env.step(0), std::logic_error);
  env.reset(3);
  EXPECT_THROW(env.step(-1), std::out_of_range);
}

// Footnote 1: with γ < 1 the test reward is γ^(−k), so a correct answer is worth
// γ^k · γ^(−k) = 1 seen from x_0, for every γ. An always-correct policy over M episodes
// (position carries over: x_0 again after each success) collects the discounted sum
// Σ_m γ^{m(k+1)} = (1 − γ^{(k+1)M}) / (1 − γ^{k+1}) in continuing time.
TEST(DeterministicDlp, FootnoteOneDiscountScalesTheTestReward) {
  const pqrl::testing::SmallGroup G(503);
  const BigInt s(100);
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  for (const double gamma : {1.0, 0.9, 0.5}) {
    const int k = 6;
    DeterministicDlp env(G.group, G.g, s, DeterministicDlpConfig{k, gamma});
    EXPECT_EQ(env.gamma(), gamma);
    EXPECT_EQ(env.test_reward(), std::pow(gamma, -k));
    auto obs = env.reset(9);
    const int episodes = 4;
    double continuing = 0.0, discount = 1.0;
    for (int m = 0; m < episodes; ++m) {
      if (m > 0) obs = env.reset();
      double episode_return = 0.0, episode_discount = 1.0;
      for (int t = 0; t <= k; ++t) {
        const int action = obs.label != 0 ? 0 : action_of_label(truth.label(obs.x));
        const auto step = env.step(action);
        episode_return += episode_discount * step.reward;
        continuing += discount * step.reward;
        episode_discount *= gamma;
        discount *= gamma;
        obs = step.observation;
      }
      EXPECT_NEAR(episode_return, 1.0, 1e-12) << "gamma " << gamma << " episode " << m;
      // The reward tells the label back (the agents' label_from_reward).
    }
    const double g = std::pow(gamma, k + 1);
    const double expected = gamma == 1.0 ? episodes : (1.0 - std::pow(g, episodes)) / (1.0 - g);
    EXPECT_NEAR(continuing, expected, 1e-12) << "gamma " << gamma;
    EXPECT_EQ(pqrl::envs::label_from_reward(pqrl::envs::DlpKind::deterministic, 0,
                                            env.test_reward(), false),
              pqrl::envs::label_of_action(0));
    EXPECT_EQ(pqrl::envs::label_from_reward(pqrl::envs::DlpKind::deterministic, 0, 0.0, false),
              -pqrl::envs::label_of_action(0));
  }
}

TEST(DeterministicDlp, DiscountOutsideTheUnitIntervalOrOverflowingIsRefused) {
  const pqrl::testing::SmallGroup G(23);
  const auto message = [&](DeterministicDlpConfig c) {
    try {
      DeterministicDlp(G.group, G.g, BigInt(1), c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message({4, 0.0}), HasSubstr("gamma 0 outside (0, 1]"));
  EXPECT_THAT(message({4, 1.5}), HasSubstr("gamma 1.5 outside (0, 1]"));
  EXPECT_THAT(message({400, 0.01}), HasSubstr("overflows"));
}

}  // namespace
