// Paired evaluation (common random numbers): every agent of a (bits, env, seed) is
// evaluated on the same instance and the same evaluation states, so the table's
// differences between agents are paired.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pqrl/envs/dlp/dlp_env.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "pqrl/learners/experiment/factory.hpp"
#include "pqrl/learners/experiment/runner.hpp"
#include "pqrl/learners/experiment/tables.hpp"

namespace {

namespace experiment = pqrl::learners::experiment;
namespace agents = pqrl::learners::agents;
using agents::EnvKind;
using pqrl::dlp::BigInt;

// Records every observation of an environment after each reset(seed) (the evaluation's
// episode starts) and the steps that follow.
class Recorder final : public pqrl::envs::ForwardingEnv<pqrl::envs::DlpObservation> {
 public:
  Recorder(pqrl::envs::DlpEnv& env, std::vector<BigInt>& log)
      : ForwardingEnv<pqrl::envs::DlpObservation>(env), log_(&log) {}
  std::unique_ptr<pqrl::envs::DlpEnv> clone() const override {
    throw std::logic_error("not cloned");
  }
  pqrl::envs::DlpObservation reset(std::uint64_t seed) override {
    auto first = wrapped().reset(seed);
    log_->push_back(first.x);
    return first;
  }
  pqrl::envs::DlpObservation reset() override { return wrapped().reset(); }
  pqrl::envs::DlpStepResult step(int action) override { return wrapped().step(action); }

 private:
  std::vector<BigInt>* log_;
};

// One cell's instance and environment, as run_cell makes them, and the states an agent
// meets in its evaluation with the cell's evaluation seed.
std::vector<BigInt> evaluation_states(const experiment::ExperimentConfig& config,
                                      const experiment::CellKey& key) {
  const auto seeds = experiment::cell_seeds(config, key);
  auto instance = experiment::default_instance_factory()(config, key, seeds.instance);
  auto env = instance->make_env(pqrl::derive_seed(seeds.instance, 1));
  auto agent = instance->make_agent(key.agent, *env, seeds.agent);
  pqrl::Rng learn(seeds.learn);
  agent->learn(*env, 200, learn);
  std::vector<BigInt> log;
  Recorder recorder(*env, log);
  pqrl::Rng eval(seeds.eval);  // the agent's own randomness: differs between agents
  agents::EvaluationConfig c{40, 20};
  agents::evaluate_agent(*agent, recorder, c, eval, experiment::evaluation_states_seed(seeds));
  return log;
}

TEST(PairedEvaluation, EveryAgentGetsTheSameInstanceAndEvaluationStates) {
  experiment::ExperimentConfig config;
  config.bits = {32};
  config.seeds = 1;
  const std::vector<std::string> classical = {"random", "tabular", "linear", "dlp-solver"};
  for (const EnvKind env : {EnvKind::sl, EnvKind::cliffwalk, EnvKind::deterministic}) {
    std::map<std::string, std::vector<BigInt>> states;
    for (const auto& agent : classical)
      states[agent] = evaluation_states(config, {32, env, agent, 0});
    for (const auto& agent : classical) {
      ASSERT_EQ(states[agent].size(), 40u);
      EXPECT_EQ(states[agent], states["random"]) << agent << " in " << agents::env_kind_name(env);
    }
    // Another seed index: another instance and other states.
    EXPECT_NE(evaluation_states(config, {32, env, "random", 1}), states["random"]);
  }
  // The seed of the evaluation states is the instance's, whatever the agent.
  const auto a = experiment::cell_seeds(config, {32, EnvKind::sl, "quantum", 0});
  const auto b = experiment::cell_seeds(config, {32, EnvKind::sl, "dnn", 0});
  EXPECT_NE(a.eval, b.eval);
  EXPECT_EQ(experiment::evaluation_states_seed(a), experiment::evaluation_states_seed(b));
}

TEST(PairedEvaluation, TheTableReportsQuantumMinusBestClassicalOnPairedEpisodes) {
  experiment::ExperimentConfig config;
  config.bits = {8};
  config.envs = {EnvKind::sl};
  config.agents = {"quantum", "random", "linear"};
  config.seeds = 2;
  config.sl.eval_episodes = 50;
  config.quantum.max_train_size = 100;
  std::vector<nlohmann::json> cells;
  const auto factory = experiment::default_instance_factory();
  std::map<std::string, std::map<int, std::vector<double>>> returns;
  for (const auto& key : experiment::grid(config)) {
    const auto cell = experiment::run_cell(config, key, factory, "test");
    ASSERT_EQ(cell.result.returns.size(), 50u);
    returns[key.agent][key.seed_index] = cell.result.returns;
    cells.push_back(experiment::to_json(cell));
  }
  const auto paired = experiment::paired_differences(config, cells);
  ASSERT_EQ(paired.size(), 1u);
  const auto& row = paired.front();
  const std::string best = row.at("best_classical");
  ASSERT_TRUE(best == "random" || best == "linear");
  // Recomputed here from the episodes' returns, pooled over the two seeds.
  std::vector<double> d;
  for (int s = 0; s < 2; ++s) {
    for (std::size_t e = 0; e < 50; ++e)
      d.push_back(returns["quantum"][s][e] - returns[best][s][e]);
  }
  const auto ci = agents::mean_ci95(d);
  EXPECT_EQ(row.at("pairs").get<std::size_t>(), 100u);
  EXPECT_DOUBLE_EQ(row.at("difference").at("mean").get<double>(), ci.mean);
  EXPECT_DOUBLE_EQ(row.at("difference").at("half_width").get<double>(), ci.half_width);
  EXPECT_NE(experiment::format_table(experiment::results_document(config, cells))
                .find("paired difference quantum - best classical"),
            std::string::npos);
}

}  // namespace
