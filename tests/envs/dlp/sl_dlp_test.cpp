#include "pqrl/envs/dlp/sl_dlp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/envs/dlp/dlp_test_groups.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::envs::SlDlp;
using pqrl::envs::SlDlpConfig;
using ::testing::HasSubstr;

TEST(SlDlp, RewardIsPlusOneExactlyForTheBruteForceLabel) {
  const pqrl::testing::SmallGroup G(467);
  const BigInt s(123);
  SlDlp env(G.group, G.g, s);
  const pqrl::dlp::Concept truth(G.group, G.g, s);  // label() solves the log by brute force
  env.reset(7);
  for (int episode = 0; episode < 200; ++episode) {
    const auto obs = env.reset();
    EXPECT_EQ(obs.label, 0) << "SL-DLP must not show labels";
    const int correct = truth.label(obs.x);
    const int action = episode % 2 == 0 ? pqrl::envs::action_of_label(correct)
                                        : pqrl::envs::action_of_label(-correct);
    const auto step = env.step(action);
    EXPECT_EQ(step.reward, episode % 2 == 0 ? 1.0 : -1.0);
    EXPECT_TRUE(step.terminated);  // H = 1
    EXPECT_FALSE(step.truncated);
  }
}

TEST(SlDlp, HorizonHGivesHStepsOfFreshStates) {
  const pqrl::testing::SmallGroup G(1019);
  SlDlp env(G.group, G.g, BigInt(5), SlDlpConfig{5, 0.9});
  EXPECT_EQ(env.horizon(), 5);
  EXPECT_DOUBLE_EQ(env.gamma(), 0.9);
  env.reset(3);
  for (int t = 1; t <= 5; ++t) {
    const auto step = env.step(pqrl::envs::action_plus_one);
    EXPECT_EQ(step.terminated, t == 5) << "step " << t;
  }
  EXPECT_THROW(env.step(0), std::logic_error);
}

TEST(SlDlp, SameSeedSameTrajectoryAndLogsAreRecorded) {
  const pqrl::testing::SmallGroup G(263);
  SlDlp a(G.group, G.g, BigInt(17), SlDlpConfig{3, 1.0});
  SlDlp b(G.group, G.g, BigInt(17), SlDlpConfig{3, 1.0});
  auto xa = a.reset(99);
  auto xb = b.reset(99);
  EXPECT_EQ(xa, xb);
  for (int t = 0; t < 2; ++t) {
    const auto ra = a.step(1);
    const auto rb = b.step(1);
    EXPECT_EQ(ra.observation, rb.observation);
    EXPECT_EQ(ra.reward, rb.reward);
    const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(a, ra.observation.x);
    ASSERT_TRUE(y.has_value());
    EXPECT_EQ(G.group.pow(G.g, *y), ra.observation.x);
  }
}

TEST(SlDlp, Works2048BitWithoutSolvingALog) {
  const auto G = pqrl::testing::smooth_group(2048, 11);
  pqrl::Rng rng(5);
  const BigInt s = pqrl::dlp::random_below(rng, G.group.order());
  SlDlp env(G.group, G.g, s);
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  for (int episode = 0; episode < 5; ++episode) {
    const auto obs = episode == 0 ? env.reset(1) : env.reset();
    EXPECT_EQ(NTL::NumBits(env.p()), 2048);
    const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(env, obs.x);
    ASSERT_TRUE(y.has_value());
    ASSERT_EQ(G.group.pow(G.g, *y), obs.x);
    const int correct = truth.label_of_log(*y);
    EXPECT_EQ(env.step(pqrl::envs::action_of_label(correct)).reward, 1.0);
  }
}

// Lemma 4's value: a policy that is right w.p. a has V(s0) = (1−γ^H)/(1−γ)·(2a − 1);
// Monte Carlo from the environment within 5 standard errors.
TEST(SlDlp, ValueOfAPolicyWithKnownAccuracyMatchesLemma4) {
  const pqrl::testing::SmallGroup G(1019);
  const BigInt s(444);
  const pqrl::dlp::Concept truth(G.group, G.g, s);
  const double gamma = 0.9, a = 0.8;
  SlDlp env(G.group, G.g, s, SlDlpConfig{3, gamma});
  pqrl::Rng agent(5);
  const int episodes = 20000;
  double sum = 0.0, sum_sq = 0.0;
  env.reset(8);
  for (int e = 0; e < episodes; ++e) {
    auto obs = env.reset();
    double ret = 0.0, discount = 1.0;
    for (;;) {
      const int label = truth.label(obs.x) * (pqrl::bernoulli(agent, a) ? 1 : -1);
      const auto step = env.step(pqrl::envs::action_of_label(label));
      ret += discount * step.reward;
      discount *= gamma;
      if (step.done()) break;
      obs = step.observation;
    }
    sum += ret;
    sum_sq += ret * ret;
  }
  const double mean = sum / episodes;
  const double sd = std::sqrt(sum_sq / episodes - mean * mean);
  const double expected = (1 - gamma * gamma * gamma) / (1 - gamma) * (2 * a - 1);  // 1.626
  EXPECT_NEAR(mean, expected, 5 * sd / std::sqrt(episodes));
}

TEST(SlDlp, BadInputsNameTheValue) {
  const pqrl::testing::SmallGroup G(23);
  try {
    SlDlp(pqrl::dlp::Group(BigInt(21)), BigInt(2), BigInt(0));
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("21"));
  }
  try {
    SlDlp(G.group, BigInt(2), BigInt(0));  // 2 is a square mod 23: not a generator
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("g = 2"));
  }
  try {
    SlDlp(G.group, G.g, BigInt(22));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("s = 22"));
  }
  try {
    SlDlp(G.group, G.g, BigInt(1), SlDlpConfig{1, 1.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gamma 1.5"));
  }
  EXPECT_THROW(SlDlp(G.group, G.g, BigInt(1), SlDlpConfig{0, 1.0}), std::invalid_argument);
  SlDlp env(G.group, G.g, BigInt(1));
  EXPECT_THROW(env.step(0), std::logic_error);  // before reset
  env.reset(1);
  try {
    env.step(2);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("action 2"));
  }
}

}  // namespace
