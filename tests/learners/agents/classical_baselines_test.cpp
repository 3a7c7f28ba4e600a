// Classical baselines and the data they can collect, on tiny instances (p < 100)
// whose labels the test double computes by brute force.
#include "pqrl/learners/agents/classical_baselines.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "pqrl/learners/agents/collect.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::from_u64;
using pqrl::envs::action_minus_one;
using pqrl::envs::action_plus_one;
using pqrl::learners::agents::BudgetedEnv;
using pqrl::learners::agents::CollectOptions;
using pqrl::learners::agents::EnvKind;
using pqrl::learners::agents::label_from_reward;
using pqrl::testing::TinyConfig;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;

TEST(LabelFromReward, InvertsEachEnvironmentsRewards) {
  EXPECT_EQ(label_from_reward(EnvKind::sl, action_plus_one, 1.0, false), +1);
  EXPECT_EQ(label_from_reward(EnvKind::sl, action_plus_one, -1.0, false), -1);
  EXPECT_EQ(label_from_reward(EnvKind::sl, action_minus_one, -1.0, false), +1);
  EXPECT_EQ(label_from_reward(EnvKind::cliffwalk, action_minus_one, 0.0, false), -1);
  EXPECT_EQ(label_from_reward(EnvKind::cliffwalk, action_minus_one, -1.0, false), +1);
  EXPECT_EQ(label_from_reward(EnvKind::deterministic, action_plus_one, 1.0, false), +1);
  EXPECT_EQ(label_from_reward(EnvKind::deterministic, action_plus_one, 0.0, false), -1);
  EXPECT_EQ(label_from_reward(EnvKind::deterministic, action_plus_one, 0.0, true), std::nullopt);
}

TEST(LabelFromReward, ImpossibleRewardNamesItself) {
  try {
    label_from_reward(EnvKind::cliffwalk, action_plus_one, 1.0, false);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("reward 1 impossible in cliffwalk"));
  }
  EXPECT_THROW(label_from_reward(EnvKind::sl, 2, 1.0, false), std::out_of_range);
}

TEST(EnvKind, FromIdAndName) {
  TinyDlpEnv env({.kind = TinyKind::cliffwalk});
  EXPECT_EQ(agents::env_kind(env), EnvKind::cliffwalk);
  EXPECT_EQ(agents::parse_env_kind("deterministic"), EnvKind::deterministic);
  EXPECT_THROW(agents::parse_env_kind("maze"), std::invalid_argument);
}

TEST(BudgetedEnv, RefusesTheStepBeyondItsBudget) {
  TinyDlpEnv env({.kind = TinyKind::sl});
  BudgetedEnv budgeted(env, 2);
  budgeted.reset(1);
  budgeted.step(0);
  budgeted.reset();
  budgeted.step(0);
  EXPECT_EQ(budgeted.remaining(), 0u);
  budgeted.reset();
  try {
    budgeted.step(0);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("budget of 2 steps exhausted"));
  }
}

TEST(CollectLabelledStates, InferredLabelsAreTheTrueOnes) {
  for (auto kind : {TinyKind::sl, TinyKind::cliffwalk, TinyKind::deterministic}) {
    TinyDlpEnv env({.kind = kind, .p = 83, .g = 2, .s = 40});
    Rng rng(7);
    const auto examples = agents::collect_labelled_states(env, 300, rng);
    ASSERT_FALSE(examples.empty());
    for (const auto& e : examples) EXPECT_EQ(e.label, env.label(pqrl::dlp::to_u64(e.x)));
  }
}

TEST(CollectLabelledStates, SlGivesOneExamplePerStep) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2});
  Rng rng(1);
  EXPECT_EQ(agents::collect_labelled_states(env, 57, rng).size(), 57u);
}

TEST(CollectLabelledStates, DistinctFirstStepsAreDistinctAndFew) {
  TinyDlpEnv env({.kind = TinyKind::cliffwalk, .p = 23, .g = 5});
  Rng rng(2);
  CollectOptions options;
  options.distinct = true;
  options.first_step_only = true;
  const auto examples = agents::collect_labelled_states(env, 500, rng, options);
  std::set<pqrl::dlp::BigInt> xs;
  for (const auto& e : examples) xs.insert(e.x);
  EXPECT_EQ(xs.size(), examples.size());
  // 500 uniform draws over 22 states miss one with probability < 22·(21/22)^500 ≈ 1e-9.
  EXPECT_EQ(examples.size(), 22u);
}

TEST(RandomAgent, StatesOneHalfEverywhere) {
  agents::RandomAgent agent;
  EXPECT_EQ(agent.probability_plus_one({from_u64(5), 0}), 0.5);
  Rng rng(3);
  int plus = 0;
  for (int i = 0; i < 4000; ++i) plus += agent.act({from_u64(5), 0}, rng) == action_plus_one;
  // Binomial(4000, 1/2): sd ≈ 31.6; 5 sd.
  EXPECT_NEAR(plus, 2000, 160);
}

TEST(TabularAgent, KnowsSeenStatesAndGuessesElsewhere) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 11});
  agents::TabularAgent agent;
  Rng rng(4);
  agent.learn(env, 10, rng);
  std::set<std::uint64_t> seen;
  for (const auto& e : agent.examples()) seen.insert(pqrl::dlp::to_u64(e.x));
  for (std::uint64_t x = 1; x < 83; ++x) {
    const double plus = *agent.probability_plus_one({from_u64(x), 0});
    if (seen.count(x)) {
      EXPECT_EQ(plus, env.label(x) > 0 ? 1.0 : 0.0) << x;
    } else {
      EXPECT_EQ(plus, 0.5) << x;
    }
  }
}

TEST(TabularAgent, DeterministicTestStateSeenInTheChainIsAnsweredRight) {
  // Search instances for one whose test state repeats a training state, and one
  // whose test state is new: the memoriser is right on the first, random on the second.
  bool found_repeat = false, found_new = false;
  for (std::uint64_t seed = 1; seed < 400 && !(found_repeat && found_new); ++seed) {
    TinyDlpEnv env({.kind = TinyKind::deterministic,
                    .p = 23,
                    .g = 5,
                    .s = 4,
                    .chain = 6,
                    .instance_seed = seed});
    const auto& chain = env.chain();
    const std::uint64_t test = chain.back();
    const bool repeat = std::find(chain.begin(), chain.end() - 1, test) != chain.end() - 1;
    agents::TabularAgent agent;
    Rng rng(seed);
    agent.begin_episode();
    auto obs = env.reset(seed);
    for (int t = 0; t < 6; ++t) obs = env.step(agent.act(obs, rng)).observation;
    ASSERT_EQ(obs.label, 0);
    const double plus = *agent.probability_plus_one(obs);
    if (repeat) {
      found_repeat = true;
      EXPECT_EQ(plus, env.label(test) > 0 ? 1.0 : 0.0);
    } else {
      found_new = true;
      EXPECT_EQ(plus, 0.5);
    }
  }
  EXPECT_TRUE(found_repeat && found_new);
}

// Feeds hand-made labelled states the way Deterministic-DLP shows them.
template <class AgentT>
void show(AgentT& agent, std::initializer_list<std::pair<std::uint64_t, int>> examples) {
  Rng rng(0);
  agent.begin_episode();
  for (auto [x, label] : examples) agent.act({from_u64(x), label}, rng);
}

TEST(NearestNeighbourAgent, TakesTheLabelOfTheClosestBitPattern) {
  TinyDlpEnv env({.kind = TinyKind::deterministic, .p = 83, .g = 2});
  agents::NearestNeighbourAgent agent;
  Rng rng(0);
  agent.learn(env, 0, rng);  // sets n = 7 bits, no examples
  show(agent, {{1, +1}, {6, -1}});
  // 7 = 0b0000111: distance 2 to 1 (0b0000001), 1 to 6 (0b0000110).
  EXPECT_EQ(agent.probability_plus_one({from_u64(7), 0}), 0.0);
  // 3 = 0b0000011: distance 1 to 1, distance 2 to 6.
  EXPECT_EQ(agent.probability_plus_one({from_u64(3), 0}), 1.0);
  // 0b1000000 = 64: distance 2 to 1, 3 to 6.
  EXPECT_EQ(agent.probability_plus_one({from_u64(64), 0}), 1.0);
  // 5 = 0b101: distance 1 to 1, 2 to 6.
  EXPECT_EQ(agent.probability_plus_one({from_u64(5), 0}), 1.0);
  agent.begin_episode();  // forgets the episode's examples
  EXPECT_EQ(agent.probability_plus_one({from_u64(7), 0}), 0.5);
}

TEST(NearestNeighbourAgent, TiesGoToTheEarliestExample) {
  TinyDlpEnv env({.kind = TinyKind::deterministic, .p = 83, .g = 2});
  agents::NearestNeighbourAgent agent;
  Rng rng(0);
  agent.learn(env, 0, rng);
  // 3 = 0b11 is at distance 1 from both 1 = 0b01 and 2 = 0b10.
  show(agent, {{1, +1}, {2, -1}});
  EXPECT_EQ(agent.probability_plus_one({from_u64(3), 0}), 1.0);
  show(agent, {{2, -1}, {1, +1}});
  EXPECT_EQ(agent.probability_plus_one({from_u64(3), 0}), 0.0);
}

TEST(LinearAgent, LearnsTheParityBitWhenLabelsFollowIt) {
  TinyDlpEnv env({.kind = TinyKind::deterministic, .p = 83, .g = 2});
  agents::LinearAgent agent;
  Rng rng(0);
  agent.learn(env, 0, rng);
  show(agent, {{1, +1},
               {3, +1},
               {9, +1},
               {17, +1},
               {33, +1},
               {2, -1},
               {4, -1},
               {10, -1},
               {18, -1},
               {34, -1}});
  for (std::uint64_t x = 1; x < 83; ++x) {
    EXPECT_EQ(agent.probability_plus_one({from_u64(x), 0}), x % 2 == 1 ? 1.0 : 0.0) << x;
  }
  // The weight of bit 0 dominates the others.
  const auto& w = agent.weights();
  for (int i = 1; i < 7; ++i) EXPECT_GT(std::abs(w[0]), std::abs(w[i]));
}

TEST(SignedBits, EncodesLowBitsAsPlusMinusOne) {
  const auto bits = agents::signed_bits(from_u64(6), 4);
  EXPECT_EQ(bits[0], -1.0);
  EXPECT_EQ(bits[1], 1.0);
  EXPECT_EQ(bits[2], 1.0);
  EXPECT_EQ(bits[3], -1.0);
  EXPECT_THROW(agents::signed_bits(from_u64(6), 0), std::invalid_argument);
}

}  // namespace
