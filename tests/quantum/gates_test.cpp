// Every gate kernel against its dense Kronecker-product matrix, on random states,
// for 1–5 qubits and every target position (every ordered pair for 2-qubit gates),
// forward and inverse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/dense_oracle.hpp"

namespace {

using namespace pqrl::quantum;
using pqrl::testing::dense_gate;
using pqrl::testing::random_state;

constexpr Gate one_qubit_gates[] = {Gate::h,  Gate::x,  Gate::y, Gate::z,
                                    Gate::rx, Gate::ry, Gate::rz};
constexpr Gate two_qubit_gates[] = {Gate::cz, Gate::cnot, Gate::rzz};

// Applies op (alone in a circuit) to `v` with the simulator, forward or inverse.
Eigen::VectorXcd simulate_op(int n, const Op& op, const Eigen::VectorXcd& v, bool inverse) {
  Circuit c(n);
  c.add(op);
  Simulator sim(c);
  StateVector state = StateVector::from_amplitudes(v);
  sim.apply_op(0, state.real_data(), inverse);
  return state.amplitudes();
}

void expect_matches_dense(int n, const Op& op, pqrl::Rng& rng) {
  const double theta = op.angle.source == AngleSource::constant ? op.angle.constant : 0.0;
  const auto u = dense_gate(n, op, theta);
  ASSERT_TRUE((u.adjoint() * u).isIdentity(1e-12)) << describe(op);
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::VectorXcd v = random_state(n, rng);
    EXPECT_LT((simulate_op(n, op, v, false) - u * v).norm(), 1e-13)
        << n << " qubits: " << describe(op);
    EXPECT_LT((simulate_op(n, op, v, true) - u.adjoint() * v).norm(), 1e-13)
        << n << " qubits, inverse: " << describe(op);
  }
}

TEST(Gates, OneQubitGatesMatchKroneckerMatricesAtEveryPosition) {
  pqrl::Rng rng(11);
  for (int n = 1; n <= 5; ++n) {
    for (int q = 0; q < n; ++q) {
      for (const Gate g : one_qubit_gates) {
        Op op{g, q, -1, {}};
        if (is_rotation(g)) op.angle = Angle::fixed(pqrl::uniform(rng, -7.0, 7.0));
        expect_matches_dense(n, op, rng);
      }
    }
  }
}

TEST(Gates, TwoQubitGatesMatchKroneckerMatricesOnEveryOrderedPair) {
  pqrl::Rng rng(12);
  for (int n = 2; n <= 5; ++n) {
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        if (a == b) continue;
        for (const Gate g : two_qubit_gates) {
          Op op{g, a, b, {}};
          if (is_rotation(g)) op.angle = Angle::fixed(pqrl::uniform(rng, -7.0, 7.0));
          expect_matches_dense(n, op, rng);
        }
      }
    }
  }
}

TEST(Gates, QubitZeroIsTheMostSignificantBit) {
  // Cirq order: X on qubit 0 of 2 qubits maps |00> to |10>, index 2.
  Circuit c(2);
  c.x(0);
  Simulator sim(c);
  sim.run();
  EXPECT_DOUBLE_EQ(sim.state().probability(2), 1.0);
  Circuit d(3);
  d.x(2);
  Simulator sim3(d);
  sim3.run();
  EXPECT_DOUBLE_EQ(sim3.state().probability(1), 1.0);
}

TEST(Gates, RotationConventionIsExpOfMinusIThetaPOverTwo) {
  // Ry(π)|0> = |1> exactly up to rounding, with amplitude +1 (= sin(π/2)); Rz(θ)|0> = e^{-iθ/2}|0>.
  Circuit c(1);
  c.ry(0, Angle::fixed(std::numbers::pi));
  Simulator sim(c);
  sim.run();
  EXPECT_NEAR(sim.state().amplitudes()[1].real(), 1.0, 1e-15);
  Circuit d(1);
  d.rz(0, Angle::fixed(0.8));
  Simulator sim2(d);
  sim2.run();
  EXPECT_NEAR(std::arg(sim2.state().amplitudes()[0]), -0.4, 1e-15);
}

}  // namespace
