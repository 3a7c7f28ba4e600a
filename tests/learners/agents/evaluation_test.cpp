// Evaluation: confidence intervals against published values, and Monte-Carlo
// estimates from the environment against the exact value of Eq. (11).
#include "pqrl/learners/agents/evaluation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/envs/dlp/cliffwalk_value.hpp"
#include "pqrl/learners/agents/classical_baselines.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;

TEST(MeanCi95, HandComputed) {
  const auto ci = agents::mean_ci95({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(ci.mean, 2.5);
  // s = sqrt(5/3), se = s/2, 1.96·se = 1.2651700…
  EXPECT_NEAR(ci.half_width, 1.96 * std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  EXPECT_NEAR(ci.half_width, 1.26517, 1e-5);
  EXPECT_EQ(agents::mean_ci95({7.0}).half_width, 0.0);
  EXPECT_THROW(agents::mean_ci95({}), std::invalid_argument);
}

TEST(WilsonCi95, PublishedIntervals) {
  // Wilson score interval, z = 1.96: 0/10 → [0, 0.2775]; 5/10 → [0.2366, 0.7634].
  const auto zero = agents::wilson_ci95(0, 10);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, 0.2775, 1e-4);
  const auto half = agents::wilson_ci95(5, 10);
  EXPECT_NEAR(half.low, 0.2366, 1e-4);
  EXPECT_NEAR(half.high, 0.7634, 1e-4);
  EXPECT_THROW(agents::wilson_ci95(3, 2), std::invalid_argument);
}

TEST(EvaluateAgent, MonteCarloCliffwalkValueMatchesTheExactOne) {
  // A memoriser that saw part of the cliff: π ∈ {0, 1/2, 1}; its exact value lies
  // strictly between V_rand and 0, and the environment's Monte-Carlo estimate covers it.
  TinyDlpEnv env(
      {.kind = TinyKind::cliffwalk, .p = 83, .g = 2, .s = 30, .gamma = 0.9, .delta = 0.5});
  agents::TabularAgent agent;
  Rng rng(5);
  agent.learn(env, 40, rng);
  const auto correct =
      agents::correct_probabilities(agent, 83, [&](std::uint64_t x) { return env.label(x); });
  const double exact = pqrl::envs::cliffwalk_exact_values(correct, 0.9, 0.5).initial_value;
  EXPECT_GT(exact, -1.0 / 1.1 + 0.05);
  EXPECT_LT(exact, -0.05);
  const auto evaluation =
      agents::evaluate_agent(agent, env, {.episodes = 20000, .max_steps = 300}, rng);
  EXPECT_NEAR(evaluation.value.mean, exact,
              1.5 * evaluation.value.half_width);  // ≈ 3 standard errors
  // Accuracy from first steps (uniform states) against the exact mean of π(i).
  double acc = 0;
  for (double c : correct) acc += c;
  acc /= static_cast<double>(correct.size());
  ASSERT_TRUE(evaluation.accuracy.has_value());
  EXPECT_NEAR(evaluation.accuracy->mean, acc, 1.5 * evaluation.accuracy->half_width);
}

TEST(EvaluateAgent, SlValueIsTwiceTheAccuracyMinusOne) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 9});
  agents::RandomAgent agent;
  Rng rng(6);
  const auto evaluation = agents::evaluate_agent(agent, env, {.episodes = 5000}, rng);
  EXPECT_NEAR(evaluation.value.mean, 2.0 * evaluation.accuracy->mean - 1.0, 1e-12);
  EXPECT_LT(std::abs(evaluation.value.mean), 1.5 * evaluation.value.half_width);
  EXPECT_EQ(evaluation.returns.size(), 5000u);
}

TEST(EvaluateAgent, DeterministicMemoriserWithTheWholeGroupInTheChainScoresOne) {
  // A chain of 400 states over 22 elements holds every state w.h.p. (miss < 22·(21/22)^400).
  TinyDlpEnv env(
      {.kind = TinyKind::deterministic, .p = 23, .g = 5, .s = 7, .gamma = 1.0, .chain = 400});
  agents::TabularAgent agent;
  Rng rng(8);
  const auto evaluation =
      agents::evaluate_agent(agent, env, {.episodes = 3, .max_steps = 1000}, rng);
  EXPECT_EQ(evaluation.returns, (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_EQ(evaluation.accuracy->mean, 1.0);
}

TEST(EvaluateAgent, DeterministicLimboKeepsAWrongAgentAtZero) {
  // An always-"+1" agent on an instance whose test label is −1 falls into limbo and stays.
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    TinyDlpEnv env({.kind = TinyKind::deterministic,
                    .p = 23,
                    .g = 5,
                    .s = 7,
                    .gamma = 1.0,
                    .chain = 3,
                    .instance_seed = seed});
    if (env.label(env.chain().back()) != -1) continue;
    struct AlwaysPlus final : agents::Agent {
      std::string name() const override { return "plus"; }
      void learn(pqrl::envs::DlpEnv&, std::uint64_t, Rng&) override {}
      int act(const pqrl::envs::DlpObservation&, Rng&) override {
        return pqrl::envs::action_plus_one;
      }
    } plus;
    Rng rng(1);
    const auto evaluation =
        agents::evaluate_agent(plus, env, {.episodes = 3, .max_steps = 100}, rng);
    EXPECT_EQ(evaluation.returns, (std::vector<double>{0.0, 0.0, 0.0}));
    // Only the first episode reached the test state; later ones sat in limbo.
    EXPECT_EQ(evaluation.accuracy->samples, 1u);
    return;
  }
  FAIL() << "no instance with a −1 test label";
}

}  // namespace
