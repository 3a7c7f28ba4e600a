// OpenQASM export: every exported circuit, read back by an independent reader
// (tests/quantum/qasm_reader.hpp: its own parser and gate matrices from the OpenQASM
// definitions) and simulated, gives pqrl's state to 1e-12; bound angles come back bit for
// bit; unbound QASM 3 bound by name gives the same state; bad values and names are refused.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/quantum/qasm.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/quantum/qasm_reader.hpp"
#include "tests/quantum/random_circuit.hpp"

namespace {

using namespace pqrl::quantum;
using pqrl::testing::QasmReader;
using ::testing::HasSubstr;
using ::testing::Not;

std::vector<double> uniform_values(pqrl::Rng& rng, int count, double lo, double hi) {
  std::vector<double> v(static_cast<std::size_t>(count));
  for (auto& x : v) x = pqrl::uniform(rng, lo, hi);
  return v;
}

std::vector<std::complex<double>> pqrl_state(const Circuit& c, const std::vector<double>& p,
                                             const std::vector<double>& s) {
  Simulator sim(c);
  sim.bind_parameters(p);
  sim.bind_input(s);
  sim.run();
  const auto& a = sim.state().amplitudes();
  return {a.data(), a.data() + a.size()};
}

// max |a_i − b_i|; the states are compared as they are, global phase included.
double distance(const std::vector<std::complex<double>>& a,
                const std::vector<std::complex<double>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(QasmExport, RandomCircuitsReadBackToTheSimulatorsState) {
  pqrl::Rng rng(2026);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 6;
    const Circuit c = pqrl::testing::random_circuit(n, 30, 5, rng);
    const auto p = uniform_values(rng, c.num_parameters(), -3.0, 3.0);
    const auto s = uniform_values(rng, c.input_dim(), -2.0, 2.0);
    const auto expected = pqrl_state(c, p, s);
    for (const auto version : {QasmVersion::qasm2, QasmVersion::qasm3}) {
      QasmReader reader;
      const std::string text = to_qasm(c, p, s, version);
      const auto state = reader.run(text);
      EXPECT_EQ(reader.num_qubits(), n);
      EXPECT_LT(distance(state, expected), 1e-12) << text;
    }
  }
}

TEST(QasmExport, BoundAnglesComeBackBitForBit) {
  pqrl::Rng rng(7);
  const Circuit c = pqrl::testing::random_circuit(3, 40, 4, rng);
  auto p = uniform_values(rng, c.num_parameters(), -3.0, 3.0);
  p[0] = 1e-5;  // no decimal point in "{:.17g}": the exporter must add one
  p[1] = 3.0;
  const auto s = uniform_values(rng, c.input_dim(), -2.0, 2.0);
  QasmReader reader;
  const std::string text = to_qasm(c, p, s, QasmVersion::qasm2);
  reader.run(text);
  std::vector<double> expected;
  for (const Op& op : c.ops()) {
    if (!is_rotation(op.gate)) continue;
    switch (op.angle.source) {
      case AngleSource::constant:
        expected.push_back(op.angle.constant);
        break;
      case AngleSource::parameter:
        expected.push_back(p[static_cast<std::size_t>(op.angle.parameter)]);
        break;
      default:
        expected.push_back(p[static_cast<std::size_t>(op.angle.parameter)] *
                           s[static_cast<std::size_t>(op.angle.input)]);
        break;
    }
  }
  ASSERT_EQ(reader.angles_seen.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(reader.angles_seen[k], expected[k]);
  // OpenQASM 2's real literals need a decimal point.
  EXPECT_THAT(text, Not(HasSubstr("(1e-05)")));
}

TEST(QasmExport, HeadersStateTheConventions) {
  Circuit c(2, 1, 2);
  c.h(0);
  c.rzz(0, 1, Angle::trainable(0));
  c.cnot(1, 0);
  const std::vector<double> p{0.5}, s{0.0, 0.0};
  const std::string q2 = to_qasm(c, p, s, QasmVersion::qasm2, {"model: test"});
  EXPECT_EQ(q2.rfind("OPENQASM 2.0;\ninclude \"qelib1.inc\";\n", 0), 0u);
  EXPECT_THAT(q2, HasSubstr("// model: test\n"));
  EXPECT_THAT(q2, HasSubstr("most significant bit"));
  EXPECT_THAT(q2, HasSubstr("global phase"));
  EXPECT_THAT(q2, HasSubstr("gate pqrl_rzz(theta) a, b { cx a, b; rz(theta) b; cx a, b; }"));
  EXPECT_THAT(q2, HasSubstr("qreg q[2];\ncreg c[2];\n"));
  EXPECT_THAT(q2, HasSubstr("cx q[1], q[0];\n"));
  EXPECT_THAT(q2, HasSubstr("measure q -> c;\n"));
  const std::string q3 = to_qasm(c, p, s, QasmVersion::qasm3);
  EXPECT_EQ(q3.rfind("OPENQASM 3.0;\ninclude \"stdgates.inc\";\n", 0), 0u);
  EXPECT_THAT(q3, HasSubstr("qubit[2] q;\nbit[2] c;\n"));
  EXPECT_THAT(q3, HasSubstr("c = measure q;\n"));
}

TEST(QasmExport, UnboundQasm3BoundByNameGivesTheSameState) {
  pqrl::Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 4;
    const Circuit c = pqrl::testing::random_circuit(n, 25, 4, rng);
    const auto p = uniform_values(rng, c.num_parameters(), -3.0, 3.0);
    const auto s = uniform_values(rng, c.input_dim(), -2.0, 2.0);
    std::vector<std::string> names;
    for (int k = 0; k < c.num_parameters(); ++k) names.push_back(fmt::format("w{}", k));
    const std::string text = to_qasm3_unbound(c, names);
    QasmReader reader;
    for (int k = 0; k < c.num_parameters(); ++k)
      reader.bindings[fmt::format("w{}", k)] = p[static_cast<std::size_t>(k)];
    for (int j = 0; j < c.input_dim(); ++j)
      reader.bindings[fmt::format("s_{}", j)] = s[static_cast<std::size_t>(j)];
    EXPECT_LT(distance(reader.run(text), pqrl_state(c, p, s)), 1e-12) << text;
  }
}

TEST(QasmExport, UnboundDeclaresOnlyWhatTheCircuitReads) {
  Circuit c(2, 3, 2);
  c.ry(0, Angle::scaled_input(2, 1));
  c.rz(1, Angle::fixed(0.25));
  const std::string text = to_qasm3_unbound(c);
  EXPECT_THAT(text, HasSubstr("input float[64] p_2;\ninput float[64] s_1;\n"));
  EXPECT_THAT(text, Not(HasSubstr("p_0")));
  EXPECT_THAT(text, Not(HasSubstr("s_0")));
  EXPECT_THAT(text, HasSubstr("ry(p_2 * s_1) q[0];\n"));
  EXPECT_THAT(text, HasSubstr("rz(0.25) q[1];\n"));
}

TEST(QasmExport, RefusesMissingOrNonFiniteValuesAndBadNames) {
  Circuit c(2, 2, 2);
  c.ry(0, Angle::scaled_input(1, 1));
  const std::vector<double> two{0.1, 0.2}, one{0.1};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message([&] { to_qasm(c, one, two, QasmVersion::qasm2); }),
              HasSubstr("1 parameters given, the circuit reads 2"));
  EXPECT_THAT(message([&] {
                to_qasm(c, two, std::vector<double>{0.0, nan}, QasmVersion::qasm3);
              }),
              HasSubstr("input[1] = nan is not finite"));
  EXPECT_THAT(message([&] { to_qasm3_unbound(c, {"a0", "2x"}); }), HasSubstr("'2x'"));
  EXPECT_THAT(message([&] { to_qasm3_unbound(c, {"a0", "measure"}); }), HasSubstr("'measure'"));
  EXPECT_THAT(message([&] { to_qasm3_unbound(c, {"s_1", "s_1"}); }), HasSubstr("given twice"));
  EXPECT_THAT(message([&] { parse_qasm_version("qasm4"); }),
              HasSubstr("unknown circuit format 'qasm4' (expected qasm2 or qasm3)"));
  for (const auto& m : {message([&] { to_qasm(c, one, two, QasmVersion::qasm2); }),
                        message([&] { parse_qasm_version("x"); })})
    EXPECT_THAT(m, Not(HasSubstr("::")));
}

}  // namespace
