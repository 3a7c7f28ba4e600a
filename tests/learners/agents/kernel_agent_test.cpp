// The implicit quantum kernel SVM agent (Appendix J.1) on tiny instances.
#include "pqrl/learners/agents/kernel_agent.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/dlp/group.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::from_u64;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;
namespace svm = pqrl::learners::svm;

std::unique_ptr<agents::QuantumKernelAgent> make_agent(TinyDlpEnv& env, std::uint64_t p,
                                                       std::uint64_t g,
                                                       agents::KernelAgentConfig config) {
  auto oracle = std::make_unique<svm::SimulationOracle>(pqrl::dlp::Group(from_u64(p)), from_u64(g));
  oracle->attach_environment(env);
  oracle->enable_solver(1 << 20);  // tests query states the draws may have missed
  return std::make_unique<agents::QuantumKernelAgent>(std::move(oracle), config);
}

TEST(QuantumKernelAgent, ExactKernelLearnsSlDlpOnEveryState) {
  // p = 83 (N = 82), k = 3: each feature interval spans 8 logs, so 200 draws give every
  // state several kernel neighbours.
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 50});
  auto agent = make_agent(env, 83, 2, {.train_size = 200, .k = 3, .shots = 0});
  Rng rng(1);
  agent->learn(env, 200, rng);
  int right = 0;
  for (std::uint64_t x = 1; x < 83; ++x) {
    const auto plus = agent->probability_plus_one({from_u64(x), 0});
    ASSERT_TRUE(plus.has_value());
    right += (*plus == 1.0) == (env.label(x) > 0);
  }
  EXPECT_GE(right, 78);  // a few boundary states may be wrong
  const auto d = agent->describe();
  EXPECT_EQ(d.at("trained_on").get<int>(), 200);
  EXPECT_EQ(d.at("training_cost").at("state_evolutions").get<int>(), 200);
  EXPECT_EQ(d.at("repair").get<std::string>(), "clip");
}

TEST(QuantumKernelAgent, ShotNoiseActsAndStatesNoProbability) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 10});
  auto agent = make_agent(env, 83, 2, {.train_size = 150, .k = 3, .shots = 50});
  Rng rng(2);
  agent->learn(env, 150, rng);
  EXPECT_FALSE(agent->probability_plus_one({from_u64(5), 0}).has_value());
  int right = 0;
  for (std::uint64_t x = 1; x < 83; ++x)
    right +=
        (agent->act({from_u64(x), 0}, rng) == pqrl::envs::action_plus_one) == (env.label(x) > 0);
  EXPECT_GE(right, 70);
  EXPECT_LT(agent->describe().at("min_eigenvalue_before_repair").get<double>(), 0.0);
}

TEST(QuantumKernelAgent, RejectsBadConfigs) {
  TinyDlpEnv env({.kind = TinyKind::sl});
  EXPECT_THROW(make_agent(env, 23, 5, {.train_size = 0}), std::invalid_argument);
  try {
    make_agent(env, 23, 5, {.train_size = 4, .c = -1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("C -1"));
  }
}

}  // namespace
