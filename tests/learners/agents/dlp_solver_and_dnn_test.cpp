// The DLP-solving classical agent and the REINFORCE DNN agent on tiny instances.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/dlp/group.hpp"
#include "pqrl/learners/agents/dlp_solver_agent.hpp"
#include "pqrl/learners/agents/dnn_agent.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::BigInt;
using pqrl::dlp::from_u64;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;

std::vector<BigInt> big(std::initializer_list<std::uint64_t> xs) {
  std::vector<BigInt> out;
  for (auto x : xs) out.push_back(from_u64(x));
  return out;
}

TEST(FitHalfInterval, HandExamples) {
  // N = 10, half 5: s' = 0 classifies {0, 2} as +1 and {5, 7} as −1: no mistake.
  EXPECT_EQ(agents::fit_half_interval(big({0, 2, 5, 7}), {+1, +1, -1, -1}, from_u64(10)), 0u);
  // Labels of s = 5: candidates 5 (index 2) is perfect; wrap-around offsets count.
  EXPECT_EQ(agents::fit_half_interval(big({0, 2, 5, 7}), {-1, -1, +1, +1}, from_u64(10)), 2u);
  // Ties go to the first index: s' = 1 and s' = 3 both make no mistake on {3 +, 8 −}.
  EXPECT_EQ(agents::fit_half_interval(big({3, 8}), {+1, -1}, from_u64(10)), 0u);
  EXPECT_THROW(agents::fit_half_interval({}, {}, from_u64(10)), std::invalid_argument);
}

TEST(DlpSolverAgent, SolvesSmallPAndLabelsNearlyEverything) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 61});
  agents::DlpSolverAgent agent(pqrl::dlp::Group(from_u64(83)), from_u64(2),
                               {.max_group_operations = 1u << 16, .train_size = 64});
  Rng rng(3);
  agent.learn(env, 400, rng);
  EXPECT_EQ(env.log_reads(), 0u);  // it computed the logs itself
  int right = 0;
  for (std::uint64_t x = 1; x < 83; ++x)
    right += (*agent.probability_plus_one({from_u64(x), 0}) == 1.0) == (env.label(x) > 0);
  // 64 distinct training logs leave s' at most a few steps from s (gaps of 82/64 on average).
  EXPECT_GE(right, 78);
  EXPECT_EQ(agent.describe()["gave_up"], false);
}

TEST(DlpSolverAgent, GivesUpAfterEightFailedLogsAndActsAtRandom) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 61});
  // One group operation cannot solve any log of a nontrivial element.
  agents::DlpSolverAgent agent(pqrl::dlp::Group(from_u64(83)), from_u64(2),
                               {.max_group_operations = 1, .train_size = 64});
  Rng rng(3);
  agent.learn(env, 400, rng);
  const auto info = agent.describe();
  EXPECT_EQ(info["gave_up"], true);
  EXPECT_LE(info["logs_attempted"].get<int>(), 8);
  EXPECT_EQ(agent.probability_plus_one({from_u64(5), 0}), 0.5);
  EXPECT_THROW(agents::DlpSolverAgent(pqrl::dlp::Group(from_u64(83)), from_u64(2),
                                      {.max_group_operations = 0}),
               std::invalid_argument);
  EXPECT_THROW(agents::DlpSolverAgent(pqrl::dlp::Group(from_u64(83)), from_u64(4), {}),
               std::domain_error);
}

TEST(DlpSolverAgent, DeterministicChainIsEnough) {
  int wins = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    TinyDlpEnv env({.kind = TinyKind::deterministic,
                    .p = 83,
                    .g = 2,
                    .s = 17,
                    .gamma = 1.0,
                    .chain = 300,
                    .instance_seed = seed});
    agents::DlpSolverAgent agent(pqrl::dlp::Group(from_u64(83)), from_u64(2),
                                 {.max_group_operations = 1u << 16, .train_size = 300});
    Rng rng(seed);
    agent.learn(env, 0, rng);
    wins += agents::evaluate_agent(agent, env, {.episodes = 1, .max_steps = 1000}, rng)
                .returns.front() == 1.0;
  }
  // 300 chain states cover all 82 (miss probability < 82·(81/82)^300 ≈ 2%), so s' ∈ {s}:
  // every test state is labelled right except with a chance of a missed boundary state.
  EXPECT_GE(wins, 9);
}

TEST(EncodeObservation, BitsThenLabel) {
  const auto s = agents::encode_observation({from_u64(5), -1}, 3);
  EXPECT_EQ(s.size(), 4);
  EXPECT_EQ(s[0], 1.0);
  EXPECT_EQ(s[1], -1.0);
  EXPECT_EQ(s[2], 1.0);
  EXPECT_EQ(s[3], -1.0);
}

TEST(DnnTrainingEnv, TruncatesAtItsBudgetWithoutSteppingTheDlpEnvironment) {
  // Replaces DlpBitsEnv (whose clones shared one count and which reported the budget's
  // end as `terminated`): clones are independent copies, and the budget truncates.
  TinyDlpEnv env({.kind = TinyKind::cliffwalk, .p = 23, .g = 5, .s = 3});
  const auto bits = agents::dnn_training_env(env, 3);
  EXPECT_EQ(bits->id(), "Cliffwalk-DLP/bits");
  EXPECT_EQ(bits->observation_space().dim(), 6);  // 5 bits of x < 23, then the label
  auto clone = bits->clone();
  auto obs = clone->reset(1);
  int real = 0;
  for (int i = 0; i < 10; ++i) {
    const auto r = clone->step(0);
    const bool cut = real == 3;
    if (cut) {
      // The budget is spent: the episode ends truncated, reward 0, the last observation
      // again, and the DLP environment is not stepped.
      EXPECT_TRUE(r.truncated);
      EXPECT_FALSE(r.terminated);
      EXPECT_EQ(r.reward, 0.0);
      EXPECT_EQ(r.observation, obs);
    } else {
      ++real;
    }
    obs = r.done() ? clone->reset() : r.observation;
  }
  EXPECT_EQ(real, 3);
  // The original was never stepped: its own budget is whole.
  bits->reset(1);
  EXPECT_FALSE(bits->step(0).truncated);
}

TEST(DnnAgent, StatesItsSoftmaxAndSpendsExactlyItsBudget) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 23, .g = 5, .s = 3});
  agents::DnnAgent agent({.hidden = {8}, .learning_rate = 0.01, .batch_size = 10, .seed = 7});
  Rng rng(1);
  agent.learn(env, 500, rng);
  EXPECT_EQ(agent.describe()["episodes"], 500);  // SL-DLP H = 1: one step per episode
  const double plus = *agent.probability_plus_one({from_u64(4), 0});
  EXPECT_GT(plus, 0.0);
  EXPECT_LT(plus, 1.0);
  int count = 0;
  for (int i = 0; i < 4000; ++i)
    count += agent.act({from_u64(4), 0}, rng) == pqrl::envs::action_plus_one;
  EXPECT_NEAR(count / 4000.0, plus, 5 * std::sqrt(plus * (1 - plus) / 4000));
}

TEST(DnnAgent, LearnsATinyTaskItCanMemorise) {
  // 22 states, 4000 labelled interactions: REINFORCE on 5 bits should beat chance clearly.
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 23, .g = 5, .s = 3});
  agents::DnnAgent agent({.hidden = {16, 16}, .learning_rate = 0.05, .batch_size = 10, .seed = 7});
  Rng rng(2);
  agent.learn(env, 4000, rng);
  double acc = 0.0;
  for (std::uint64_t x = 1; x < 23; ++x) {
    const double plus = *agent.probability_plus_one({from_u64(x), 0});
    acc += env.label(x) > 0 ? plus : 1.0 - plus;
  }
  EXPECT_GT(acc / 22.0, 0.7);
}

}  // namespace
