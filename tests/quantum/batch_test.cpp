// Batched runs against single Simulator runs: the same bits for every state and every
// expectation, on random circuits of every gate kind and angle source.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/quantum/batch.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using ::testing::HasSubstr;

TEST(BatchSimulator, EveryStateEqualsASingleRunBitForBit) {
  pqrl::Rng rng(41);
  for (int n = 1; n <= 7; ++n) {
    Circuit c = pqrl::testing::random_circuit(n, 60, 5, rng);
    if (n == 7) {  // the policies' Ry·Rz pairs (one pass in both simulators)
      c = Circuit(4, 5, 4);
      for (int q = 0; q < 4; ++q) {
        c.h(q);
        c.ry(q, Angle::trainable(q));
        c.rz(q, Angle::scaled_input(4, q));
        c.rzz(q, (q + 1) % 4, Angle::trainable(q));
        c.ry(q, Angle::scaled_input(q, q));
        c.rz(q, Angle::trainable(4));
      }
    }
    std::vector<double> p(5);
    for (auto& v : p) v = pqrl::uniform(rng, -2.0, 2.0);
    const std::size_t batch = 77;  // two full blocks of lanes and a partial one
    const auto d = static_cast<std::size_t>(c.input_dim());
    std::vector<double> inputs(batch * d);
    for (auto& v : inputs) v = pqrl::uniform(rng, -1.5, 1.5);
    BatchSimulator batched(c);
    batched.bind_parameters(p);
    batched.run(inputs, batch);
    Eigen::VectorXd diagonal(Eigen::Index{1} << c.num_qubits());
    for (auto& v : diagonal) v = pqrl::uniform(rng, -1.0, 1.0);
    const auto observable = DiagonalObservable::from_diagonal(diagonal);
    std::vector<double> values(batch);
    batched.expectations(observable.span(), values);
    Simulator single(c);
    single.bind_parameters(p);
    StateVector state(c.num_qubits());
    for (std::size_t b = 0; b < batch; ++b) {
      single.bind_input(std::span<const double>(inputs).subspan(b * d, d));
      single.run();
      batched.state(b, state);
      ASSERT_EQ(state.amplitudes(), single.state().amplitudes()) << n << " qubits, input " << b;
      EXPECT_EQ(values[b], observable.expectation(single.state()));
    }
  }
}

TEST(BatchSimulator, BadSizesThrowNamingTheValues) {
  Circuit c(2);
  c.ry(0, Angle::scaled_input(0, 1));
  BatchSimulator sim(c);
  const std::vector<double> inputs(6, 0.1);
  try {
    sim.run(inputs, 3);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameters never bound"));
  }
  sim.bind_parameters(std::vector<double>{0.5});
  try {
    sim.run(inputs, 4);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("6 input values for 4 inputs of length 2"));
  }
  sim.run(inputs, 3);
  StateVector out(2);
  EXPECT_THROW(sim.state(3, out), std::out_of_range);
  EXPECT_THROW(BatchSimulator(Circuit(13)), std::invalid_argument);
}

}  // namespace
