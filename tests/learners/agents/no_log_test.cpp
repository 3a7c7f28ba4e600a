// Classical baselines never receive a discrete log: their only inputs are
// DlpObservation {x, label} (exactly these two fields) and rewards, and running every
// one of them, learning and acting, in every environment kind of a logging test
// double never reads the double's log record. The quantum agent, given its oracle,
// does read it (positive control), so the counter can fail.
#include <gtest/gtest.h>

#include <memory>
#include <type_traits>

#include "pqrl/dlp/group.hpp"
#include "pqrl/learners/agents/classical_baselines.hpp"
#include "pqrl/learners/agents/dlp_solver_agent.hpp"
#include "pqrl/learners/agents/dnn_agent.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "pqrl/learners/agents/quantum_agents.hpp"
#include "tests/learners/agents/tiny_dlp_env.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::from_u64;
using pqrl::testing::TinyDlpEnv;
using pqrl::testing::TinyKind;
namespace agents = pqrl::learners::agents;

TEST(NoLog, ObservationHoldsOnlyXAndLabel) {
  pqrl::envs::DlpObservation observation{from_u64(5), 1};
  auto [x, label] = observation;  // compiles only for exactly two public fields
  EXPECT_EQ(x, 5);
  EXPECT_EQ(label, 1);
  static_assert(std::is_same_v<decltype(observation.x), pqrl::dlp::BigInt>);
  static_assert(std::is_same_v<decltype(observation.label), int>);
}

std::vector<std::unique_ptr<agents::Agent>> classical_agents() {
  std::vector<std::unique_ptr<agents::Agent>> list;
  list.push_back(std::make_unique<agents::RandomAgent>());
  list.push_back(std::make_unique<agents::TabularAgent>());
  list.push_back(std::make_unique<agents::NearestNeighbourAgent>());
  list.push_back(std::make_unique<agents::LinearAgent>());
  list.push_back(std::make_unique<agents::DnnAgent>(agents::DnnAgentConfig{{8}, 0.01, 10, 1}));
  list.push_back(std::make_unique<agents::DlpSolverAgent>(
      pqrl::dlp::Group(from_u64(83)), from_u64(2), agents::DlpSolverConfig{1u << 16, 32, 0}));
  return list;
}

TEST(NoLog, ClassicalBaselinesNeverReadTheLogRecord) {
  for (auto kind : {TinyKind::sl, TinyKind::cliffwalk, TinyKind::deterministic}) {
    for (auto& agent : classical_agents()) {
      TinyDlpEnv env({.kind = kind,
                      .p = 83,
                      .g = 2,
                      .s = 30,
                      .gamma = kind == TinyKind::deterministic ? 1.0 : 0.9,
                      .chain = 40});
      Rng rng(1);
      agents::BudgetedEnv budgeted(env, 200);
      agent->learn(budgeted, 200, rng);
      agents::evaluate_agent(*agent, env, {.episodes = 20, .max_steps = 60}, rng);
      EXPECT_EQ(env.log_reads(), 0u) << agent->name();
    }
  }
}

TEST(NoLog, TheQuantumAgentReadsItThroughItsOracle) {
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 30});
  auto oracle = std::make_unique<pqrl::learners::svm::SimulationOracle>(
      pqrl::dlp::Group(from_u64(83)), from_u64(2));
  oracle->attach_environment(env);
  agents::QuantumAgent agent(std::move(oracle), {.train_size = 30, .votes = 1, .k = 1});
  Rng rng(1);
  agent.learn(env, 30, rng);
  EXPECT_GE(env.log_reads(), 30u);
}

TEST(NoLog, BudgetedEnvDoesNotForwardTheRecord) {
  // An agent handed the budget wrapper cannot reach the record through it either:
  // an oracle attached to the wrapper finds nothing.
  TinyDlpEnv env({.kind = TinyKind::sl, .p = 83, .g = 2, .s = 30});
  agents::BudgetedEnv budgeted(env, 10);
  const auto x = budgeted.reset(4).x;
  EXPECT_EQ(pqrl::envs::SimulationOracleAccess::recorded_log(budgeted, x), std::nullopt);
  EXPECT_EQ(env.log_reads(), 0u);
  EXPECT_TRUE(pqrl::envs::SimulationOracleAccess::recorded_log(env, x).has_value());
}

}  // namespace
