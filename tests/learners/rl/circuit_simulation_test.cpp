// TrainerConfig::simulation / RunRequest::simulation: REINFORCE with the fused circuit
// simulation (the Euler pass from quantum::euler_min_qubits) trains to the same
// parameters as op by op up to rounding, is part of the run's identity only when chosen,
// round-trips through the run description, and is refused where it has no meaning.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_spec.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace {

using namespace pqrl::learners::rl;
namespace policies = pqrl::learners::policies;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// CognitiveRadio with as many channels as the Euler threshold has qubits, and a SOFTMAX
// model of that size (one Z_q per channel; the preset stops at 5 channels).
RunRequest radio(policies::CircuitSimulation simulation) {
  const int n = pqrl::quantum::euler_min_qubits;
  policies::PqcModel m;
  m.qubits = n;
  m.depth = 2;
  m.topology = policies::Topology::circular;
  m.trainable_entanglement = true;
  for (int q = 0; q < n; ++q) m.observables.push_back({{{q}, 1.0, q}});
  RunRequest r;
  r.env = "CognitiveRadio";
  r.channels = n;
  r.pqc_model = m;
  r.episodes = 12;
  r.seed = 4;
  r.simulation = simulation;
  return r;
}

Eigen::VectorXd trained(const RunSpec& spec) {
  auto env = make_env(spec);
  auto policy = make_policy(spec, *env);
  ReinforceTrainer trainer(*env, *policy, spec.trainer);
  trainer.run();
  return trainer.policy().parameters();
}

TEST(TrainingCircuitSimulation, FusedTrainsToOpByOpsParametersUpToRounding) {
  const RunSpec exact = paper_run_spec(radio(policies::CircuitSimulation::op_by_op));
  const RunSpec fused = paper_run_spec(radio(policies::CircuitSimulation::fused));
  ASSERT_EQ(exact.model.pqc.qubits, pqrl::quantum::euler_min_qubits);
  const Eigen::VectorXd a = trained(exact);
  const Eigen::VectorXd b = trained(fused);
  ASSERT_EQ(a.size(), b.size());
  auto env = make_env(exact);
  const Eigen::VectorXd initial = make_policy(exact, *env)->parameters();
  EXPECT_GT((a - initial).cwiseAbs().maxCoeff(), 1e-4);  // it trained
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-8);
}

// The configuration decides: a policy handed in fused trains op by op under a default
// configuration (the same bits as a policy never switched), and the other way round.
TEST(TrainingCircuitSimulation, TheConfigurationDecidesHowTheClonesSimulate) {
  const RunSpec exact = paper_run_spec(radio(policies::CircuitSimulation::op_by_op));
  auto env = make_env(exact);
  auto plain = make_policy(exact, *env);
  auto switched = plain->clone();
  dynamic_cast<policies::PqcPolicy&>(*switched).set_simulation(policies::CircuitSimulation::fused);
  ReinforceTrainer a(*env, *plain, exact.trainer);
  ReinforceTrainer b(*env, *switched, exact.trainer);
  a.run();
  b.run();
  EXPECT_EQ(a.policy().parameters(), b.policy().parameters());
  EXPECT_EQ(dynamic_cast<const policies::PqcPolicy&>(b.policy()).simulation(),
            policies::CircuitSimulation::op_by_op);
  const RunSpec fused = paper_run_spec(radio(policies::CircuitSimulation::fused));
  ReinforceTrainer c(*env, *plain, fused.trainer);
  EXPECT_EQ(dynamic_cast<const policies::PqcPolicy&>(c.policy()).simulation(),
            policies::CircuitSimulation::fused);
}

TEST(TrainingCircuitSimulation, OnlyAFusedRunRecordsItAndTheDescriptionRoundTrips) {
  const RunSpec exact = paper_run_spec(radio(policies::CircuitSimulation::op_by_op));
  EXPECT_FALSE(to_json(exact).at("trainer").contains("simulator"));
  const RunSpec fused = paper_run_spec(radio(policies::CircuitSimulation::fused));
  const auto json = to_json(fused);
  EXPECT_EQ(json.at("trainer").at("simulator"), "fused");
  EXPECT_NE(run_settings_hash(fused), run_settings_hash(exact));
  const RunSpec back = run_spec_from_json(json);
  EXPECT_EQ(back.trainer.simulation, policies::CircuitSimulation::fused);
  EXPECT_EQ(to_json(back), json);
}

TEST(TrainingCircuitSimulation, BadValuesAndTheDnnAreRefusedNamingTheValue) {
  auto json = to_json(paper_run_spec(radio(policies::CircuitSimulation::fused)));
  json["trainer"]["simulator"] = "euler";
  EXPECT_THAT([&] { run_spec_from_json(json); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'euler'")));
  json["trainer"]["simulator"] = "op-by-op";
  EXPECT_THAT([&] { run_spec_from_json(json); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("leave it out")));
  RunRequest dnn = radio(policies::CircuitSimulation::fused);
  dnn.pqc_model.reset();
  dnn.model = "dnn";
  EXPECT_THAT([&] { paper_run_spec(dnn); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not to the dnn")));
  // A trainer given a DNN policy with a fused config says so too.
  RunRequest plain = radio(policies::CircuitSimulation::op_by_op);
  plain.pqc_model.reset();
  plain.model = "dnn";
  const RunSpec dnn_spec = paper_run_spec(plain);
  auto env = make_env(dnn_spec);
  auto policy = make_policy(dnn_spec, *env);
  TrainerConfig config = dnn_spec.trainer;
  config.simulation = policies::CircuitSimulation::fused;
  EXPECT_THAT([&] { ReinforceTrainer trainer(*env, *policy, config); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("needs a PQC policy")));
}

}  // namespace
