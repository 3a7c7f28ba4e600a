// The simulated quantum agents (Lemmas 4–6) on tiny instances, against facts derived
// by hand from Appendix J's geometry: with k = 1 on p = 23 (N = 22, 2^k = 2, half 11,
// m_k = ceil(2/√2) = 2), h_{s'} says +1 exactly on logs s' … s'+9, while f_s is +1 on
// s … s+10. So h_s errs on one state (log s+10), h_{s+1} on one (log s), every other
// candidate on at least three: argmin over a set holding every state picks s or s+1.
#include "pqrl/learners/agents/quantum_agents.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "pqrl/dlp/group.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::from_u64;
using pqrl::dlp::to_u64;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;
namespace svm = pqrl::learners::svm;

std::unique_ptr<agents::QuantumAgent> make_agent(TinyDlpEnv& env, std::uint64_t p, std::uint64_t g,
                                                 agents::QuantumAgentConfig config) {
  auto oracle = std::make_unique<svm::SimulationOracle>(pqrl::dlp::Group(from_u64(p)), from_u64(g));
  oracle->attach_environment(env);
  return std::make_unique<agents::QuantumAgent>(std::move(oracle), config);
}

TEST(MajorityProbability, HandComputed) {
  EXPECT_DOUBLE_EQ(agents::majority_probability({0.5, 0.5, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(agents::majority_probability({1.0, 1.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(agents::majority_probability({1.0, 0.0, 0.0}), 0.0);
  // 0.9³ + 3·0.9²·0.1 = 0.972.
  EXPECT_NEAR(agents::majority_probability({0.9, 0.9, 0.9}), 0.972, 1e-15);
  EXPECT_DOUBLE_EQ(agents::majority_probability({0.3}), 0.3);
  EXPECT_THROW(agents::majority_probability({}), std::invalid_argument);
}

TEST(QuantumAgent, RejectsBadConfigs) {
  TinyDlpEnv env({.kind = TinyKind::sl});
  EXPECT_THROW(make_agent(env, 23, 5, {.train_size = 0}), std::invalid_argument);
  try {
    make_agent(env, 23, 5, {.train_size = 4, .votes = 2});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("votes 2"));
  }
}

TEST(QuantumAgent, DeterministicChainCoveringTheGroupGivesSPrimeSOrSPlusOne) {
  // p = 23, g = 5, s = 4; three segments of 200 chain states each.
  for (std::uint64_t seed : {1, 2, 3}) {
    TinyDlpEnv env({.kind = TinyKind::deterministic,
                    .p = 23,
                    .g = 5,
                    .s = 4,
                    .gamma = 1.0,
                    .chain = 600,
                    .instance_seed = seed});
    // Every segment must hold every one of the 22 states for the hand fact to apply.
    for (int m = 0; m < 3; ++m) {
      std::set<std::uint64_t> seen(env.chain().begin() + 200 * m,
                                   env.chain().begin() + 200 * (m + 1));
      ASSERT_EQ(seen.size(), 22u) << "seed " << seed << " segment " << m;
    }
    auto agent = make_agent(env, 23, 5, {.train_size = 200, .votes = 3, .k = 1});
    Rng rng(seed);
    agent->learn(env, 0, rng);
    const auto evaluation =
        agents::evaluate_agent(*agent, env, {.episodes = 1, .max_steps = 1000}, rng);
    ASSERT_EQ(agent->classifiers().size(), 3u);
    for (const auto& c : agent->classifiers()) {
      const auto s_prime = to_u64(c.s_prime());
      EXPECT_TRUE(s_prime == 4 || s_prime == 5) << s_prime;
    }
    // The test state is labelled right unless its log is the one boundary state
    // (s + 10 = 14 for s' = s, s = 4 for s' = s + 1) of a majority of the classifiers.
    const std::uint64_t test_log = env.log_of(env.chain().back());
    int wrong_votes = 0;
    for (const auto& c : agent->classifiers()) {
      const auto s_prime = to_u64(c.s_prime());
      wrong_votes += (s_prime == 4 && test_log == 14) || (s_prime == 5 && test_log == 4);
    }
    EXPECT_EQ(evaluation.returns.front(), wrong_votes >= 2 ? 0.0 : 1.0);
  }
}

TEST(QuantumAgent, SlAgentIsNearOptimalAndReadsLogsOnlyThroughItsOracle) {
  // p = 83 (N = 82), k = 1: the noiseless h_s errs on 1 of 82 states.
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 50});
  auto agent = make_agent(env, 83, 2, {.train_size = 300, .votes = 3, .k = 1});
  Rng rng(9);
  agent->learn(env, 900, rng);
  EXPECT_GT(env.log_reads(), 0u);  // the positive control of the classical no-log test
  ASSERT_EQ(agent->classifiers().size(), 3u);
  int right = 0;
  // Exact policy on every state: 900 draws emitted all 82 (else the oracle would throw).
  int states = 0;
  for (std::uint64_t x = 1; x < 83; ++x) {
    const auto plus = agent->probability_plus_one({from_u64(x), 0});
    ASSERT_TRUE(plus.has_value());
    ++states;
    right += (*plus == 1.0) == (env.label(x) > 0);
  }
  EXPECT_EQ(states, 82);
  // At most the two boundary states per side can be wrong for s' ∈ {s−1 … s+1}.
  EXPECT_GE(right, 79);
}

TEST(QuantumAgent, ShotNoiseProbabilityMatchesActingFrequency) {
  // Few shots make boundary decisions random; the stated π(+1|x) must be the law of act().
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 50});
  auto agent = make_agent(
      env, 83, 2, {.train_size = 200, .votes = 3, .k = 3, .noise = {svm::NoiseKind::shots, 6}});
  Rng rng(4);
  agent->learn(env, 600, rng);
  int checked = 0;
  for (std::uint64_t x = 1; x < 83 && checked < 3; ++x) {
    const double plus = *agent->probability_plus_one({from_u64(x), 0});
    if (plus < 0.1 || plus > 0.9) continue;
    ++checked;
    const int trials = 4000;
    int count = 0;
    for (int i = 0; i < trials; ++i)
      count += agent->act({from_u64(x), 0}, rng) == pqrl::envs::action_plus_one;
    const double sd = std::sqrt(plus * (1 - plus) / trials);
    EXPECT_NEAR(count / static_cast<double>(trials), plus, 5 * sd) << "x = " << x;
  }
  EXPECT_GT(checked, 0);
}

TEST(QuantumAgent, CliffwalkTrainsOnDistinctStates) {
  TinyDlpEnv env(
      {.kind = TinyKind::cliffwalk, .p = 83, .g = 2, .s = 20, .gamma = 0.9, .delta = 0.9});
  auto agent = make_agent(env, 83, 2, {.train_size = 20, .votes = 3, .k = 1});
  Rng rng(5);
  agent->learn(env, 2000, rng);
  const auto info = agent->describe();
  // 60 distinct states wanted, 82 exist: three segments of 20 distinct states each.
  EXPECT_EQ(info["segment_sizes"], (std::vector<std::size_t>{20, 20, 20}));
  const auto evaluation =
      agents::evaluate_agent(*agent, env, {.episodes = 300, .max_steps = 100}, rng);
  EXPECT_GT(evaluation.accuracy->mean, 0.9);
}

}  // namespace
