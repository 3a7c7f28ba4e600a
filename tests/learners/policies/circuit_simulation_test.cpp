// PqcPolicy::set_simulation: the fused circuit simulation (quantum::fastest_options, the
// Euler pass from quantum::euler_min_qubits) against the default op-by-op one, on
// policies large enough to switch path: π, ∇log π and the shot estimates equal to
// rounding, clones keep the choice, names parse both ways.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

// The layered ansatz of the simulator benchmarks at `qubits` qubits (SOFTMAX with two
// actions, circular trainable Rzz) and its RAW twin (parity of qubits 0 and 1).
PqcModel layered(int qubits, PolicyKind kind) {
  PqcModel m;
  m.kind = kind;
  m.qubits = qubits;
  m.depth = 3;
  m.topology = Topology::circular;
  m.trainable_entanglement = true;
  if (kind == PolicyKind::softmax) {
    m.observables = {{{{0, 1}, 1.0, 0}, {{2}, 0.5, 1}}, {{{0, 1}, -1.0, 0}}};
  } else {
    m.projectors.assign(2, {});
    for (std::uint64_t i = 0; i < (std::uint64_t{1} << qubits); ++i) {
      const int parity = static_cast<int>(((i >> (qubits - 1)) ^ (i >> (qubits - 2))) & 1);
      m.projectors[static_cast<std::size_t>(parity)].push_back(i);
    }
  }
  return m;
}

Eigen::VectorXd parameters_for(const PqcModel& m, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  for (Eigen::Index k = l.lambda_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, -1.5, 1.5);
  return p;
}

Eigen::VectorXd input_for(int n, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  Eigen::VectorXd s(n);
  for (auto& v : s) v = pqrl::uniform(rng, -1.2, 1.2);
  return s;
}

TEST(CircuitSimulation, NamesParseBothWaysAndBadNamesAreNamed) {
  for (const auto s : {CircuitSimulation::op_by_op, CircuitSimulation::fused})
    EXPECT_EQ(parse_circuit_simulation(circuit_simulation_name(s)), s);
  EXPECT_EQ(circuit_simulation_name(CircuitSimulation::fused), "fused");
  try {
    parse_circuit_simulation("euler");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'euler'"));
    EXPECT_THAT(e.what(), HasSubstr("not one of op-by-op, fused"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("::")));
  }
}

// Above the threshold the fused policy runs the Euler pass; its π and ∇log π (every
// group: φ, θ, λ through the encoding angles, w) equal the op-by-op policy's to rounding.
TEST(CircuitSimulation, FusedPolicyEqualsOpByOpToRounding) {
  for (const int n : {pqrl::quantum::euler_min_qubits, 10}) {
    for (const auto kind : {PolicyKind::softmax, PolicyKind::raw}) {
      const PqcModel m = layered(n, kind);
      const Eigen::VectorXd p = parameters_for(m, 5 + static_cast<std::uint64_t>(n));
      auto exact = make_pqc_policy(m, p);
      auto fused = make_pqc_policy(m, p);
      fused->set_simulation(CircuitSimulation::fused);
      ASSERT_EQ(fused->simulation(), CircuitSimulation::fused);
      EXPECT_EQ(exact->simulation(), CircuitSimulation::op_by_op);
      for (std::uint64_t trial = 0; trial < 3; ++trial) {
        const Eigen::VectorXd s = input_for(n, 100 + trial);
        Eigen::VectorXd pe, pf, ge, gf;
        exact->probabilities(s, pe);
        fused->probabilities(s, pf);
        ASSERT_EQ(pe.size(), pf.size());
        for (Eigen::Index a = 0; a < pe.size(); ++a) EXPECT_NEAR(pe[a], pf[a], 1e-12) << n;
        const int action = static_cast<int>(trial % 2);
        const double le = exact->grad_log_prob(s, action, ge);
        const double lf = fused->grad_log_prob(s, action, gf);
        EXPECT_NEAR(le, lf, 1e-11);
        ASSERT_EQ(ge.size(), gf.size());
        double largest = 0.0;
        for (Eigen::Index k = 0; k < ge.size(); ++k) {
          EXPECT_NEAR(ge[k], gf[k], 1e-10) << "n " << n << " entry " << k;
          largest = std::max(largest, std::abs(ge[k]));
        }
        EXPECT_GT(largest, 1e-3);  // a gradient worth comparing
      }
    }
  }
}

// The switch is real: the fused policy's state is the Euler pass's, not op by op's (the
// two agree to rounding but not in every bit on a circuit this size).
TEST(CircuitSimulation, FusedPolicyRunsAnotherPathThanOpByOp) {
  const PqcModel m = layered(10, PolicyKind::softmax);
  const Eigen::VectorXd p = parameters_for(m, 9);
  auto exact = make_pqc_policy(m, p);
  auto fused = make_pqc_policy(m, p);
  fused->set_simulation(CircuitSimulation::fused);
  const Eigen::VectorXd s = input_for(10, 3);
  const auto& a = exact->state(s);
  const auto& b = fused->state(s);
  double diff = 0.0;
  for (Eigen::Index i = 0; i < a.amplitudes().size(); ++i)
    diff = std::max(diff, std::abs(a.amplitudes()[i] - b.amplitudes()[i]));
  EXPECT_GT(diff, 0.0);
  EXPECT_LT(diff, 1e-12);
}

// Below the threshold the fused choice is op by op itself: the same bits.
TEST(CircuitSimulation, SmallPoliciesStayOpByOpBitForBit) {
  const PqcModel m = preset_model("cartpole-softmax", 5);
  pqrl::Rng rng(2);
  const Eigen::VectorXd p = initial_parameters(m, rng);
  auto exact = make_pqc_policy(m, p);
  auto fused = make_pqc_policy(m, p);
  fused->set_simulation(CircuitSimulation::fused);
  const Eigen::VectorXd s = input_for(4, 8);
  Eigen::VectorXd ge, gf;
  exact->grad_log_prob(s, 1, ge);
  fused->grad_log_prob(s, 1, gf);
  for (Eigen::Index k = 0; k < ge.size(); ++k) EXPECT_EQ(ge[k], gf[k]) << k;
}

// clone() keeps the choice, and so do parameter updates; switching back restores op by
// op's bits.
TEST(CircuitSimulation, ClonesAndParameterUpdatesKeepTheChoice) {
  const PqcModel m = layered(9, PolicyKind::softmax);
  const Eigen::VectorXd p = parameters_for(m, 4);
  auto policy = make_pqc_policy(m, p);
  policy->set_simulation(CircuitSimulation::fused);
  auto copy = policy->clone();
  auto* pqc = dynamic_cast<PqcPolicy*>(copy.get());
  ASSERT_NE(pqc, nullptr);
  EXPECT_EQ(pqc->simulation(), CircuitSimulation::fused);
  const Eigen::VectorXd q = parameters_for(m, 6);
  pqc->set_parameters(q);
  auto exact = make_pqc_policy(m, q);
  const Eigen::VectorXd s = input_for(9, 1);
  Eigen::VectorXd ge, gf;
  exact->grad_log_prob(s, 0, ge);
  pqc->grad_log_prob(s, 0, gf);
  for (Eigen::Index k = 0; k < ge.size(); ++k) EXPECT_NEAR(ge[k], gf[k], 1e-10) << k;
  pqc->set_simulation(CircuitSimulation::op_by_op);
  pqc->grad_log_prob(s, 0, gf);
  for (Eigen::Index k = 0; k < ge.size(); ++k) EXPECT_EQ(ge[k], gf[k]) << k;
}

// Batched calls of a fused policy run row by row on its own simulator: every row equals
// its single calls bit for bit (BatchSimulator would give op by op's bits instead).
TEST(CircuitSimulation, BatchedCallsOfAFusedPolicyEqualItsSingleCalls) {
  const PqcModel m = layered(9, PolicyKind::softmax);
  auto policy = std::make_unique<SoftmaxPqcPolicy>(m, parameters_for(m, 8));
  policy->set_simulation(CircuitSimulation::fused);
  const std::size_t rows = 5;
  std::vector<double> inputs;
  std::vector<int> actions;
  for (std::size_t b = 0; b < rows; ++b) {
    const Eigen::VectorXd s = input_for(9, 40 + b);
    inputs.insert(inputs.end(), s.data(), s.data() + s.size());
    actions.push_back(static_cast<int>(b % 2));
  }
  const auto np = static_cast<std::size_t>(policy->num_parameters());
  std::vector<double> probabilities(rows * 2), log_probs(rows), gradients(rows * np);
  policy->probabilities_batch(inputs, rows, probabilities);
  policy->grad_log_prob_batch(inputs, actions, log_probs, gradients);
  for (std::size_t b = 0; b < rows; ++b) {
    const Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(inputs.data() + 9 * b, 9);
    Eigen::VectorXd p, g;
    policy->probabilities(s, p);
    for (Eigen::Index a = 0; a < p.size(); ++a)
      EXPECT_EQ(probabilities[b * 2 + static_cast<std::size_t>(a)], p[a]) << b;
    EXPECT_EQ(log_probs[b], policy->grad_log_prob(s, actions[b], g)) << b;
    for (std::size_t k = 0; k < np; ++k)
      EXPECT_EQ(gradients[b * np + k], g[static_cast<Eigen::Index>(k)]) << b << " " << k;
  }
}

// The estimated (parameter-shift) path runs its shifted circuits on the same simulator:
// exact shifts on the fused policy equal the adjoint gradient to rounding.
TEST(CircuitSimulation, ParameterShiftOnTheFusedPolicyMatchesItsAdjointGradient) {
  const PqcModel m = layered(8, PolicyKind::softmax);
  const Eigen::VectorXd p = parameters_for(m, 12);
  auto policy = make_pqc_policy(m, p);
  policy->set_simulation(CircuitSimulation::fused);
  const Eigen::VectorXd s = input_for(8, 2);
  pqrl::Rng rng(1);
  Eigen::VectorXd probabilities, shifted, adjoint;
  policy->estimated_probabilities(s, rng, probabilities);
  policy->estimated_grad_log_prob(s, 1, rng, shifted);
  policy->grad_log_prob(s, 1, adjoint);
  ASSERT_EQ(shifted.size(), adjoint.size());
  for (Eigen::Index k = 0; k < adjoint.size(); ++k) EXPECT_NEAR(shifted[k], adjoint[k], 1e-9) << k;
}

}  // namespace
