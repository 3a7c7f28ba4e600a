// SOFTMAX-PQC over many (s, a) rows in one call (probabilities_batch, grad_log_prob_batch,
// run on quantum::BatchSimulator) against the single calls row by row: the same bits, for
// every SOFTMAX preset, batch sizes across blocks of lanes, and a model with X/Y letters
// (row by row inside the batched call).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

Eigen::VectorXd random_parameters(const PqcModel& m, pqrl::Rng& rng) {
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  for (Eigen::Index k = l.lambda_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, -1.5, 1.5);
  return p;
}

void expect_rows_equal_single_calls(const PqcModel& model, std::size_t batch, pqrl::Rng& rng) {
  SoftmaxPqcPolicy policy(model, random_parameters(model, rng));
  policy.set_beta(pqrl::uniform(rng, 0.5, 3.0));
  const auto d = static_cast<std::size_t>(policy.input_dim());
  const auto a = static_cast<std::size_t>(policy.num_actions());
  const auto np = static_cast<std::size_t>(policy.num_parameters());
  std::vector<double> inputs(batch * d);
  for (auto& x : inputs) x = pqrl::uniform(rng, -2.0, 2.0);
  std::vector<int> actions(batch);
  for (auto& act : actions) act = static_cast<int>(pqrl::uniform_below(rng, a));
  std::vector<double> probs(batch * a), log_probs(batch), grads(batch * np);
  policy.probabilities_batch(inputs, batch, probs);
  policy.grad_log_prob_batch(inputs, actions, log_probs, grads);
  Eigen::VectorXd s(static_cast<Eigen::Index>(d)), p, g;
  for (std::size_t b = 0; b < batch; ++b) {
    for (std::size_t i = 0; i < d; ++i) s[static_cast<Eigen::Index>(i)] = inputs[b * d + i];
    policy.probabilities(s, p);
    for (std::size_t k = 0; k < a; ++k)
      ASSERT_EQ(probs[b * a + k], p[static_cast<Eigen::Index>(k)])
          << "row " << b << " action " << k;
    const double lp = policy.grad_log_prob(s, actions[b], g);
    ASSERT_EQ(log_probs[b], lp) << "row " << b;
    for (std::size_t k = 0; k < np; ++k)
      ASSERT_EQ(grads[b * np + k], g[static_cast<Eigen::Index>(k)])
          << "row " << b << " entry " << k;
  }
}

TEST(SoftmaxPqcBatch, EveryRowEqualsTheSingleCallsBitForBit) {
  pqrl::Rng rng(51);
  int softmax_presets = 0;
  for (const auto& name : preset_names()) {
    const PqcModel model = preset_model(name);
    if (model.kind != PolicyKind::softmax) continue;
    ++softmax_presets;
    for (const std::size_t batch : {std::size_t{1}, std::size_t{32}, std::size_t{45}}) {
      SCOPED_TRACE(name + ", batch " + std::to_string(batch));
      expect_rows_equal_single_calls(model, batch, rng);
    }
  }
  EXPECT_GE(softmax_presets, 2);
}

TEST(SoftmaxPqcBatch, PauliModelsGoRowByRowWithTheSameResults) {
  const PqcModel model = model_from_json(nlohmann::json::parse(R"({
    "qubits": 3, "depth": 2, "topology": "circular", "trainable_entanglement": true,
    "kind": "softmax", "beta": 1.3,
    "observables": [
      [{"pauli": "XY", "qubits": [0, 2], "coefficient": 1.0, "weight": 0},
       {"z": [1], "coefficient": 0.5, "weight": 1}],
      [{"pauli": "YZ", "qubits": [1, 0], "coefficient": -0.7, "weight": 2}]]})"));
  pqrl::Rng rng(52);
  expect_rows_equal_single_calls(model, 20, rng);
}

TEST(SoftmaxPqcBatch, BadRowsThrowNamingTheValues) {
  const PqcModel model = preset_model("cartpole-softmax");
  pqrl::Rng rng(53);
  SoftmaxPqcPolicy policy(model, initial_parameters(model, rng));
  std::vector<double> inputs(8, 0.1), probs(4), log_probs(2);
  std::vector<double> grads(2 * static_cast<std::size_t>(policy.num_parameters()));
  inputs[6] = std::nan("");
  try {
    policy.probabilities_batch(inputs, 2, probs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("input 1 [2] = nan is not a finite number"));
  }
  EXPECT_THROW(policy.probabilities_batch(inputs, 3, probs), std::invalid_argument);
  inputs[6] = 0.2;
  const std::vector<int> bad_action{0, 2};
  EXPECT_THROW(policy.grad_log_prob_batch(inputs, bad_action, log_probs, grads), std::out_of_range);
}

}  // namespace
