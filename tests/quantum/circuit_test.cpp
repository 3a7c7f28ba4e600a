// Circuits: validation at the boundary, and whole random circuits (every gate kind,
// every angle source) against the dense product of their gate matrices.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/dense_oracle.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using pqrl::testing::random_circuit;
using ::testing::HasSubstr;

TEST(Circuit, RandomCircuitsMatchTheDenseProduct) {
  pqrl::Rng rng(21);
  for (int n = 1; n <= 5; ++n) {
    for (int trial = 0; trial < 4; ++trial) {
      const Circuit c = random_circuit(n, 40, 6, rng);
      std::vector<double> p(6), x(static_cast<std::size_t>(n));
      for (auto& v : p) v = pqrl::uniform(rng, -2.0, 2.0);
      for (auto& v : x) v = pqrl::uniform(rng, -1.5, 1.5);
      Simulator sim(c);
      sim.bind_parameters(p);
      sim.bind_input(x);
      sim.run();
      const Eigen::VectorXcd expected = pqrl::testing::dense_state(c, p, x);
      EXPECT_LT((sim.state().amplitudes() - expected).norm(), 1e-12) << n << " qubits\n"
                                                                     << c.to_string();
      EXPECT_NEAR(sim.state().norm_squared(), 1.0, 1e-13);
    }
  }
}

TEST(Simulator, FusedRyRzStepsGiveTheSameBitsAsOpByOp) {
  Circuit c(3, 2, 3);
  for (int q = 0; q < 3; ++q) {
    c.h(q);
    c.ry(q, Angle::trainable(0));
    c.rz(q, Angle::scaled_input(1, q));
  }
  c.ry(1, Angle::fixed(0.3));
  c.rz(1, Angle::fixed(-1.1));
  c.ry(0, Angle::fixed(0.2));
  c.rz(2, Angle::fixed(0.4));  // different qubit: not fused
  Simulator sim(c);
  std::size_t fused = 0;
  for (const auto& step : sim.steps()) fused += step.fused ? 1 : 0;
  EXPECT_EQ(fused, 4u);
  EXPECT_EQ(sim.steps().size(), c.size() - 4);
  sim.bind_parameters(std::vector<double>{0.9, -0.7});
  sim.bind_input(std::vector<double>{0.5, 1.5, -2.0});
  sim.run();
  StateVector by_op(3);
  for (std::size_t k = 0; k < c.size(); ++k) sim.apply_op(k, by_op.real_data(), false);
  EXPECT_EQ(sim.state().amplitudes(), by_op.amplitudes());
}

TEST(Circuit, RebindingParametersAndInputGivesTheSameStateAsAFreshSimulator) {
  pqrl::Rng rng(22);
  const Circuit c = random_circuit(3, 30, 4, rng);
  Simulator reused(c);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> p(4), x(3);
    for (auto& v : p) v = pqrl::uniform(rng, -2.0, 2.0);
    for (auto& v : x) v = pqrl::uniform(rng, -2.0, 2.0);
    // Bind in both orders: input first, then parameters must update the encoding angles too.
    reused.bind_input(x);
    reused.bind_parameters(p);
    reused.run();
    Simulator fresh(c);
    fresh.bind_parameters(p);
    fresh.bind_input(x);
    fresh.run();
    EXPECT_EQ(reused.state().amplitudes(), fresh.state().amplitudes());
  }
}

TEST(Circuit, RunShiftedEqualsShiftingTheAngle) {
  Circuit c(2, 0, 2);
  c.h(0);
  c.ry(1, Angle::trainable(0));
  c.rzz(0, 1, Angle::scaled_input(1, 0));
  Simulator sim(c);
  sim.bind_parameters(std::vector<double>{0.3, 0.7});
  sim.bind_input(std::vector<double>{1.5, 0.0});
  sim.run_shifted(2, 0.25);
  const Eigen::VectorXcd shifted = sim.state().amplitudes();
  sim.bind_input(std::vector<double>{1.5 + 0.25 / 0.7, 0.0});
  sim.run();
  EXPECT_LT((shifted - sim.state().amplitudes()).norm(), 1e-14);
}

TEST(Circuit, SizesFollowTheLargestIndices) {
  Circuit c(3);
  c.ry(2, Angle::scaled_input(4, 1));
  c.rz(0, Angle::trainable(2));
  EXPECT_EQ(c.num_parameters(), 5);
  EXPECT_EQ(c.input_dim(), 2);
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(c.to_string(), "ry q2 p[4]*s[1]\nrz q0 p[2]\n");
}

TEST(Circuit, BadOpsThrowNamingTheOp) {
  Circuit c(2);
  try {
    c.h(2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("qubit 2 outside [0, 2)"));
  }
  EXPECT_THROW(c.cz(1, 1), std::invalid_argument);
  EXPECT_THROW(c.add({Gate::ry, 0, -1, {}}), std::invalid_argument);
  EXPECT_THROW(c.add({Gate::h, 0, -1, Angle::fixed(1.0)}), std::invalid_argument);
  EXPECT_THROW(c.add({Gate::h, 0, 1, {}}), std::invalid_argument);
  EXPECT_THROW(c.rx(0, Angle::trainable(-1)), std::invalid_argument);
  EXPECT_THROW(Circuit(0), std::invalid_argument);
  EXPECT_THROW(Circuit(31), std::invalid_argument);
  EXPECT_THROW(Circuit(2, -1), std::invalid_argument);
  const Circuit declared(2, 5, 3);
  EXPECT_EQ(declared.num_parameters(), 5);
  EXPECT_EQ(declared.input_dim(), 3);
}

TEST(Simulator, UnboundOrMisSizedBindingsThrow) {
  Circuit c(2);
  c.ry(0, Angle::scaled_input(0, 1));
  Simulator sim(c);
  try {
    sim.run();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameters never bound"));
  }
  EXPECT_THROW(sim.bind_parameters(std::vector<double>{1.0, 2.0}), std::invalid_argument);
  sim.bind_parameters(std::vector<double>{1.0});
  EXPECT_THROW(sim.run(), std::logic_error);
  try {
    sim.bind_input(std::vector<double>{1.0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("input of length 1, the circuit reads 2"));
  }
  sim.bind_input(std::vector<double>{1.0, 2.0});
  EXPECT_NO_THROW(sim.run());
  EXPECT_THROW(sim.run_shifted(1, 0.1), std::out_of_range);
}

}  // namespace
