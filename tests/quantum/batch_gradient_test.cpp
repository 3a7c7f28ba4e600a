// Batched adjoint gradients against AdjointDifferentiator on single Simulator runs (the
// same bits for every state, gradient entry and value) and against central finite
// differences of single runs (an independent truth), on random circuits of every gate
// kind and angle source, batch sizes below, at and across blocks of lanes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/quantum/adjoint.hpp"
#include "pqrl/quantum/batch.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using ::testing::HasSubstr;

constexpr int params = 5;

// The policies' layer shape: Ry·Rz pairs (one fused pass) with both, one or neither
// angle trainable, Rzz and Rx with every angle source.
Circuit layered_circuit() {
  Circuit c(4, params, 4);
  for (int q = 0; q < 4; ++q) {
    c.h(q);
    c.ry(q, Angle::trainable(q));
    c.rz(q, Angle::scaled_input(4, q));
    c.rzz(q, (q + 1) % 4, Angle::trainable(q));
    c.ry(q, Angle::fixed(0.3 * q - 0.5));
    c.rz(q, Angle::trainable(4));
    c.ry(q, Angle::scaled_input(q, (q + 2) % 4));
    c.rz(q, Angle::fixed(1.1 - 0.2 * q));
    c.ry(q, Angle::fixed(0.7));
    c.rz(q, Angle::fixed(-0.4));
    c.rx(q, Angle::scaled_input(q, q));
    c.cz(q, (q + 3) % 4);
  }
  return c;
}

std::vector<Circuit> test_circuits(pqrl::Rng& rng) {
  std::vector<Circuit> circuits;
  for (int n = 1; n <= 6; ++n)
    circuits.push_back(pqrl::testing::random_circuit(n, 60, params, rng));
  circuits.push_back(layered_circuit());
  return circuits;
}

std::vector<double> random_values(std::size_t count, double low, double high, pqrl::Rng& rng) {
  std::vector<double> v(count);
  for (auto& x : v) x = pqrl::uniform(rng, low, high);
  return v;
}

TEST(BatchGradient, EveryRowEqualsAdjointDifferentiatorBitForBit) {
  pqrl::Rng rng(43);
  for (const Circuit& c : test_circuits(rng)) {
    const int n = c.num_qubits();
    const auto dim = std::size_t{1} << n;
    const auto d = static_cast<std::size_t>(c.input_dim());
    const auto p = random_values(params, -2.0, 2.0, rng);
    BatchSimulator batched(c);
    batched.bind_parameters(p);
    Simulator single(c);
    single.bind_parameters(p);
    AdjointDifferentiator adjoint(n);
    for (const std::size_t batch :
         {std::size_t{1}, std::size_t{31}, std::size_t{32}, std::size_t{33}, std::size_t{77}}) {
      const auto inputs = random_values(batch * d, -1.5, 1.5, rng);
      const auto shared = random_values(dim, -1.0, 1.0, rng);
      const auto per_state = random_values(batch * dim, -1.0, 1.0, rng);
      batched.run(inputs, batch);
      std::vector<double> grads(batch * params), values(batch);
      std::vector<double> grads_each(batch * params), values_each(batch);
      batched.gradients(shared, grads, values);
      batched.gradients_per_state(per_state, grads_each, values_each);
      std::vector<double> expected(params);
      for (std::size_t b = 0; b < batch; ++b) {
        single.bind_input(std::span<const double>(inputs).subspan(b * d, d));
        single.run();
        const double value = adjoint.gradient(single, shared, expected);
        EXPECT_EQ(values[b], value) << n << " qubits, batch " << batch << ", state " << b;
        for (int k = 0; k < params; ++k) {
          ASSERT_EQ(grads[b * params + static_cast<std::size_t>(k)],
                    expected[static_cast<std::size_t>(k)])
              << n << " qubits, batch " << batch << ", state " << b << ", parameter " << k;
        }
        const double value_each = adjoint.gradient(
            single, std::span<const double>(per_state).subspan(b * dim, dim), expected);
        EXPECT_EQ(values_each[b], value_each) << n << " qubits, batch " << batch << ", state " << b;
        for (int k = 0; k < params; ++k) {
          ASSERT_EQ(grads_each[b * params + static_cast<std::size_t>(k)],
                    expected[static_cast<std::size_t>(k)])
              << n << " qubits, batch " << batch << ", state " << b << ", parameter " << k;
        }
      }
    }
  }
}

TEST(BatchGradient, MatchesCentralFiniteDifferences) {
  pqrl::Rng rng(44);
  const double h = 1e-5;
  for (const Circuit& c : test_circuits(rng)) {
    const int n = c.num_qubits();
    const auto dim = std::size_t{1} << n;
    const auto d = static_cast<std::size_t>(c.input_dim());
    const std::size_t batch = 40;
    const auto p = random_values(params, -2.0, 2.0, rng);
    const auto inputs = random_values(batch * d, -1.5, 1.5, rng);
    const auto diagonals = random_values(batch * dim, -1.0, 1.0, rng);
    BatchSimulator batched(c);
    batched.bind_parameters(p);
    batched.run(inputs, batch);
    std::vector<double> grads(batch * params);
    batched.gradients_per_state(diagonals, grads, {});
    Simulator single(c);
    for (std::size_t b = 0; b < batch; ++b) {
      const std::span<const double> m(diagonals.data() + b * dim, dim);
      const auto value_at = [&](const std::vector<double>& q) {
        single.bind_parameters(q);
        single.bind_input(std::span<const double>(inputs).subspan(b * d, d));
        single.run();
        return expectation_diagonal(single.state(), m);
      };
      for (std::size_t k = 0; k < params; ++k) {
        auto plus = p, minus = p;
        plus[k] += h;
        minus[k] -= h;
        const double fd = (value_at(plus) - value_at(minus)) / (2.0 * h);
        EXPECT_NEAR(grads[b * params + k], fd, 1e-7)
            << n << " qubits, state " << b << ", parameter " << k;
      }
    }
  }
}

TEST(BatchGradient, BadSizesAndStaleParametersThrow) {
  Circuit c(2, 1, 2);
  c.ry(0, Angle::scaled_input(0, 1));
  c.rz(1, Angle::trainable(0));
  BatchSimulator sim(c);
  sim.bind_parameters(std::vector<double>{0.5});
  sim.run(std::vector<double>(6, 0.1), 3);
  const std::vector<double> diagonal(4, 1.0);
  std::vector<double> grads(3), values(3), short_grads(2), short_values(2);
  try {
    sim.gradients(diagonal, short_grads, values);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gradients of length 2 (expected 3 states × 1 parameters)"));
  }
  EXPECT_THROW(sim.gradients(std::vector<double>(3), grads, values), std::invalid_argument);
  EXPECT_THROW(sim.gradients(diagonal, grads, short_values), std::invalid_argument);
  try {
    sim.gradients_per_state(diagonal, grads, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("4 diagonal values for 3 states of 4 amplitudes"));
  }
  sim.gradients(diagonal, grads, {});  // values may be skipped
  sim.bind_parameters(std::vector<double>{0.7});
  try {
    sim.gradients(diagonal, grads, values);
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameters were bound after the last run"));
  }
}

}  // namespace
