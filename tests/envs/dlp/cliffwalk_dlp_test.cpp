#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/envs/dlp/cliffwalk_value.hpp"
#include "tests/envs/dlp/dlp_test_groups.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::envs::action_of_label;
using pqrl::envs::CliffwalkDlp;
using pqrl::envs::CliffwalkDlpConfig;
using ::testing::HasSubstr;

CliffwalkDlpConfig config(double delta, double gamma = 0.9) {
  CliffwalkDlpConfig c;
  c.delta = delta;
  c.gamma = gamma;
  return c;
}

TEST(CliffwalkDlp, NoSlipWalksTheNaturalOrderWithCircularBoundary) {
  const pqrl::testing::SmallGroup G(23);
  const BigInt s(4);
  CliffwalkDlp env(G.group, G.g, s, config(0.0));
  const auto labels = pqrl::envs::all_labels(pqrl::dlp::Concept(G.group, G.g, s));
  auto obs = env.reset(1);
  long x = NTL::conv<long>(obs.x);
  bool wrapped = false;
  for (int t = 0; t < 60; ++t) {
    const auto step = env.step(action_of_label(labels[static_cast<std::size_t>(x - 1)]));
    EXPECT_EQ(step.reward, 0.0);
    ASSERT_FALSE(step.done());
    const long next = NTL::conv<long>(step.observation.x);
    EXPECT_EQ(next, x == 22 ? 1 : x + 1) << "from state " << x;
    wrapped |= x == 22;
    x = next;
  }
  EXPECT_TRUE(wrapped);
  EXPECT_EQ(env.slips(), 0u);
  // A wrong action: −1 and the end of the episode.
  const auto death = env.step(action_of_label(-labels[static_cast<std::size_t>(x - 1)]));
  EXPECT_EQ(death.reward, -1.0);
  EXPECT_TRUE(death.terminated);
  EXPECT_THROW(env.step(0), std::logic_error);
}

TEST(CliffwalkDlp, SlipFrequencyIsDeltaWithinBinomialTolerance) {
  const pqrl::testing::SmallGroup G(1019);
  const BigInt s(300);
  const double delta = 0.3;
  CliffwalkDlp env(G.group, G.g, s, config(delta));
  const auto labels = pqrl::envs::all_labels(pqrl::dlp::Concept(G.group, G.g, s));
  auto obs = env.reset(2024);
  const int steps = 40000;
  int non_successor = 0;
  for (int t = 0; t < steps; ++t) {
    const long x = NTL::conv<long>(obs.x);
    const auto step = env.step(action_of_label(labels[static_cast<std::size_t>(x - 1)]));
    const long next = NTL::conv<long>(step.observation.x);
    if (next != (x == 1018 ? 1 : x + 1)) ++non_successor;
    obs = step.observation;
  }
  const double rate = static_cast<double>(env.slips()) / steps;
  const double sigma = std::sqrt(delta * (1 - delta) / steps);
  EXPECT_NEAR(rate, delta, 5 * sigma);
  // Every jump off the path is a slip; a slip lands on the successor w.p. 1/(p−1).
  EXPECT_LE(non_successor, static_cast<int>(env.slips()));
  EXPECT_GE(non_successor, static_cast<int>(env.slips()) - 30);
}

TEST(CliffwalkDlp, HorizonTruncatesAndSameSeedSameTrajectory) {
  const pqrl::testing::SmallGroup G(83);
  CliffwalkDlpConfig c = config(0.5);
  c.horizon = 4;
  CliffwalkDlp a(G.group, G.g, BigInt(9), c), b(G.group, G.g, BigInt(9), c);
  const auto labels = pqrl::envs::all_labels(pqrl::dlp::Concept(G.group, G.g, BigInt(9)));
  auto oa = a.reset(5);
  auto ob = b.reset(5);
  for (int t = 1; t <= 4; ++t) {
    ASSERT_EQ(oa, ob);
    const int action = action_of_label(labels[static_cast<std::size_t>(NTL::conv<long>(oa.x) - 1)]);
    const auto ra = a.step(action);
    const auto rb = b.step(action);
    EXPECT_EQ(ra.truncated, t == 4);
    EXPECT_FALSE(ra.terminated);
    EXPECT_EQ(ra.observation, rb.observation);
    oa = ra.observation;
    ob = rb.observation;
  }
}

TEST(CliffwalkDlp, LabelsOfDeterministicMovesComeFromTheSolverAndAreCached) {
  const auto G = pqrl::testing::smooth_group(256, 3);
  pqrl::Rng rng(8);
  const BigInt s = pqrl::dlp::random_below(rng, G.group.order());
  CliffwalkDlp env(G.group, G.g, s, config(0.0));
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  auto obs = env.reset(4);
  for (int t = 0; t < 6; ++t) {
    const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(env, obs.x);
    ASSERT_TRUE(y.has_value());
    ASSERT_EQ(G.group.pow(G.g, *y), obs.x);
    const auto step = env.step(action_of_label(truth.label_of_log(*y)));
    ASSERT_EQ(step.reward, 0.0);
    EXPECT_EQ(step.observation.x, obs.x + 1);
    obs = step.observation;
  }
  EXPECT_EQ(env.solved_logs(), 6u);
}

TEST(CliffwalkDlp, DeltaOneNeedsNoSolverAt2048Bits) {
  const auto G = pqrl::testing::smooth_group(2048, 5);
  CliffwalkDlpConfig c = config(1.0);
  c.max_group_operations_per_log = 1;  // any solve would throw
  CliffwalkDlp env(G.group, G.g, BigInt(12345), c);
  const pqrl::dlp::Concept truth(G.group, G.g, BigInt(12345));
  auto obs = env.reset(6);
  for (int t = 0; t < 5; ++t) {
    const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(env, obs.x);
    ASSERT_TRUE(y.has_value());
    const auto step = env.step(action_of_label(truth.label_of_log(*y)));
    EXPECT_EQ(step.reward, 0.0);
    obs = step.observation;
  }
  EXPECT_EQ(env.solved_logs(), 0u);
}

TEST(CliffwalkDlp, SolverBudgetExceededOnSafePrimeNamesTheState) {
  const auto G = pqrl::testing::safe_group(64, 9);
  CliffwalkDlpConfig c = config(0.0);
  c.max_group_operations_per_log = 1000;
  CliffwalkDlp env(G.group, G.g, BigInt(77), c);
  const pqrl::dlp::Concept truth(G.group, G.g, BigInt(77));
  const auto obs = env.reset(1);
  const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(env, obs.x);
  ASSERT_TRUE(y.has_value());
  try {
    env.step(action_of_label(truth.label_of_log(*y)));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(pqrl::dlp::to_string(obs.x + 1)));
  }
}

TEST(CliffwalkDlp, BadInputsNameTheValue) {
  const pqrl::testing::SmallGroup G(23);
  try {
    CliffwalkDlp(G.group, G.g, BigInt(0), config(1.2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("delta 1.2"));
  }
  try {
    CliffwalkDlp(G.group, G.g, BigInt(0), config(0.5, -0.1));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gamma -0.1"));
  }
  CliffwalkDlpConfig c = config(0.5);
  c.horizon = 0;
  EXPECT_THROW(CliffwalkDlp(G.group, G.g, BigInt(0), c), std::invalid_argument);
  EXPECT_THROW(CliffwalkDlp(G.group, BigInt(4), BigInt(0)), std::domain_error);
  EXPECT_THROW(CliffwalkDlp(G.group, G.g, BigInt(-1)), std::invalid_argument);
}

}  // namespace
