// quantum::fastest_options: op by op below euler_min_qubits, the Euler pass with 2-qubit
// blocks from it, and a simulator built with it equal to op by op to rounding (random
// circuits of every gate kind on both sides of the threshold).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using ::testing::HasSubstr;

TEST(FastestOptions, OpByOpBelowTheThresholdAndTheEulerPassFromIt) {
  for (int n = 1; n < euler_min_qubits; ++n) {
    const SimulatorOptions o = fastest_options(n, 2);
    EXPECT_EQ(o.fusion_qubits, 0) << n;
    EXPECT_FALSE(o.euler) << n;
  }
  for (const int n : {euler_min_qubits, 12, 20, max_qubits}) {
    const SimulatorOptions o = fastest_options(n, 2);
    EXPECT_EQ(o.fusion_qubits, 2) << n;
    EXPECT_TRUE(o.euler) << n;
    EXPECT_EQ(o.execution.threads, 2) << n;
    EXPECT_EQ(o.execution.thread_min_qubits, FusedExecution{}.thread_min_qubits);
  }
  EXPECT_EQ(fastest_options(12).execution.threads, 1);
}

TEST(FastestOptions, BadSizesAndThreadCountsAreNamed) {
  for (const int n : {0, -3, max_qubits + 1}) {
    try {
      fastest_options(n);
      FAIL() << n;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::to_string(n) + " qubits"));
      EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("::")));
    }
  }
  EXPECT_THROW(fastest_options(10, 0), std::invalid_argument);
}

TEST(FastestOptions, SimulatorsBuiltWithThemEqualOpByOp) {
  pqrl::Rng rng(31);
  for (const int n : {euler_min_qubits - 1, euler_min_qubits, 10}) {
    const Circuit c = pqrl::testing::random_circuit(n, 160, 6, rng);
    std::vector<double> p(6), s(static_cast<std::size_t>(n));
    for (auto& v : p) v = pqrl::uniform(rng, -2.0, 2.0);
    for (auto& v : s) v = pqrl::uniform(rng, -1.0, 1.0);
    Simulator exact(c);
    Simulator fast(c, fastest_options(n));
    for (Simulator* sim : {&exact, &fast}) {
      sim->bind_parameters(p);
      sim->bind_input(s);
      sim->run();
    }
    EXPECT_EQ(fast.euler() != nullptr, n >= euler_min_qubits);
    const auto& a = exact.state().amplitudes();
    const auto& b = fast.state().amplitudes();
    for (Eigen::Index i = 0; i < a.size(); ++i) ASSERT_LT(std::abs(a[i] - b[i]), 1e-12) << n;
  }
}

}  // namespace
