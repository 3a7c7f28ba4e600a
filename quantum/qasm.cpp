#include "pqrl/quantum/qasm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace pqrl::quantum {

namespace {

// Words a name may not take: OpenQASM 3 keywords and types, the gate and register
// names the file itself uses, and the built-in constants.
const std::set<std::string, std::less<>>& reserved_words() {
  static const std::set<std::string, std::less<>> words{
      "OPENQASM", "include", "qubit",   "bit",      "qreg",  "creg",     "gate",     "measure",
      "reset",    "barrier", "input",   "output",   "float", "int",      "uint",     "angle",
      "bool",     "const",   "let",     "if",       "else",  "for",      "while",    "in",
      "return",   "def",     "U",       "CX",       "cx",    "h",        "x",        "y",
      "z",        "rx",      "ry",      "rz",       "cz",    "pqrl_rzz", "q",        "c",
      "pi",       "tau",     "euler",   "theta",    "a",     "b",        "gphase",   "ctrl",
      "inv",      "pow",     "negctrl", "box",      "delay", "stretch",  "duration", "complex",
      "array",    "extern",  "break",   "continue", "end",   "true",     "false"};
  return words;
}

bool is_identifier(std::string_view name) {
  if (name.empty()) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(name.front())) return false;
  return std::all_of(name.begin(), name.end(),
                     [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

// 17 significant digits (a double read back is the same double), always with a decimal
// point: OpenQASM 2's grammar has no real literal without one ("1e-05" is not valid there).
std::string number(double value) {
  std::string text = fmt::format("{:.17g}", value);
  const bool has_point = text.find('.') != std::string::npos;
  if (!has_point) {
    const auto e = text.find_first_of("eE");
    text.insert(e == std::string::npos ? text.size() : e, ".0");
  }
  return text;
}

bool uses_rzz(const Circuit& circuit) {
  return std::any_of(circuit.ops().begin(), circuit.ops().end(),
                     [](const Op& op) { return op.gate == Gate::rzz; });
}

std::string header(const Circuit& circuit, QasmVersion version,
                   const std::vector<std::string>& comment) {
  std::string out = version == QasmVersion::qasm2 ? "OPENQASM 2.0;\ninclude \"qelib1.inc\";\n"
                                                  : "OPENQASM 3.0;\ninclude \"stdgates.inc\";\n";
  out += "// Written by pqrl.\n";
  for (const auto& line : comment) out += "// " + line + "\n";
  out += fmt::format(
      "// Qubits: q[i] is pqrl's qubit i ({} qubits); pqrl's amplitude index has qubit 0 as\n"
      "//   its most significant bit (Cirq order; Qiskit prints q[0] as the least significant).\n"
      "// Gates: rx, ry, rz(t) = exp(-i t P/2); pqrl_rzz(t) = exp(-i t Z(x)Z/2); cx: control\n"
      "//   first.{}\n",
      circuit.num_qubits(),
      version == QasmVersion::qasm2
          ? " qelib1.inc's rz is u1 = diag(1, e^{it}): equal up to a global phase,\n"
            "//   which OpenQASM 2 does not track"
          : "");
  if (uses_rzz(circuit)) out += "gate pqrl_rzz(theta) a, b { cx a, b; rz(theta) b; cx a, b; }\n";
  return out;
}

std::string registers(const Circuit& circuit, QasmVersion version) {
  const int n = circuit.num_qubits();
  return version == QasmVersion::qasm2 ? fmt::format("qreg q[{0}];\ncreg c[{0}];\n", n)
                                       : fmt::format("qubit[{0}] q;\nbit[{0}] c;\n", n);
}

std::string measurement(QasmVersion version) {
  return version == QasmVersion::qasm2 ? "measure q -> c;\n" : "c = measure q;\n";
}

const char* qasm_gate_name(Gate gate) {
  switch (gate) {
    case Gate::cnot:
      return "cx";
    case Gate::rzz:
      return "pqrl_rzz";
    default:
      return gate_name(gate);
  }
}

// One statement: name[(angle)] q[a][, q[b]];
std::string statement(const Op& op, const std::string& angle) {
  std::string text = qasm_gate_name(op.gate);
  if (is_rotation(op.gate)) text += "(" + angle + ")";
  text += fmt::format(" q[{}]", op.qubit0);
  if (is_two_qubit(op.gate)) text += fmt::format(", q[{}]", op.qubit1);
  return text + ";\n";
}

void check_values(std::span<const double> values, int needed, const char* what) {
  if (values.size() < static_cast<std::size_t>(needed)) {
    throw std::invalid_argument(fmt::format("circuit export: {} {} given, the circuit reads {}",
                                            values.size(), what, needed));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(
          fmt::format("circuit export: {}[{}] = {} is not finite", what, i, values[i]));
    }
  }
}

}  // namespace

QasmVersion parse_qasm_version(std::string_view name) {
  if (name == "qasm2") return QasmVersion::qasm2;
  if (name == "qasm3") return QasmVersion::qasm3;
  throw std::invalid_argument(
      fmt::format("unknown circuit format '{}' (expected qasm2 or qasm3)", name));
}

std::string to_qasm(const Circuit& circuit, std::span<const double> parameters,
                    std::span<const double> input, QasmVersion version,
                    const std::vector<std::string>& comment) {
  check_values(parameters, circuit.num_parameters(), "parameters");
  check_values(input, circuit.input_dim(), "input");
  std::string out = header(circuit, version, comment) + registers(circuit, version);
  for (const Op& op : circuit.ops()) {
    double theta = 0.0;
    switch (op.angle.source) {
      case AngleSource::none:
        break;
      case AngleSource::constant:
        theta = op.angle.constant;
        break;
      case AngleSource::parameter:
        theta = parameters[static_cast<std::size_t>(op.angle.parameter)];
        break;
      case AngleSource::scaled_input:
        // The same product, in the same order, as the simulator's binding.
        theta = parameters[static_cast<std::size_t>(op.angle.parameter)] *
                input[static_cast<std::size_t>(op.angle.input)];
        break;
    }
    out += statement(op, number(theta));
  }
  return out + measurement(version);
}

std::string to_qasm3_unbound(const Circuit& circuit,
                             const std::vector<std::string>& parameter_names,
                             const std::vector<std::string>& comment) {
  const auto num_parameters = static_cast<std::size_t>(circuit.num_parameters());
  std::vector<std::string> names(num_parameters);
  for (std::size_t k = 0; k < num_parameters; ++k)
    names[k] = k < parameter_names.size() ? parameter_names[k] : fmt::format("p_{}", k);
  std::vector<std::string> inputs(static_cast<std::size_t>(circuit.input_dim()));
  for (std::size_t j = 0; j < inputs.size(); ++j) inputs[j] = fmt::format("s_{}", j);

  // Only what the circuit reads is declared, in index order: parameters, then inputs.
  std::vector<bool> reads_parameter(num_parameters, false), reads_input(inputs.size(), false);
  for (const Op& op : circuit.ops()) {
    if (op.angle.source == AngleSource::parameter || op.angle.source == AngleSource::scaled_input)
      reads_parameter[static_cast<std::size_t>(op.angle.parameter)] = true;
    if (op.angle.source == AngleSource::scaled_input)
      reads_input[static_cast<std::size_t>(op.angle.input)] = true;
  }
  std::set<std::string, std::less<>> seen;
  auto declare = [&](const std::string& name) {
    if (!is_identifier(name) || reserved_words().count(name) > 0) {
      throw std::invalid_argument(fmt::format(
          "circuit export: parameter name '{}' is not a free OpenQASM identifier", name));
    }
    if (!seen.insert(name).second) {
      throw std::invalid_argument(
          fmt::format("circuit export: parameter name '{}' given twice", name));
    }
    return fmt::format("input float[64] {};\n", name);
  };
  std::string out = header(circuit, QasmVersion::qasm3, comment);
  for (std::size_t k = 0; k < num_parameters; ++k)
    if (reads_parameter[k]) out += declare(names[k]);
  for (std::size_t j = 0; j < inputs.size(); ++j)
    if (reads_input[j]) out += declare(inputs[j]);
  out += registers(circuit, QasmVersion::qasm3);
  for (const Op& op : circuit.ops()) {
    std::string angle;
    switch (op.angle.source) {
      case AngleSource::none:
        break;
      case AngleSource::constant:
        angle = number(op.angle.constant);
        break;
      case AngleSource::parameter:
        angle = names[static_cast<std::size_t>(op.angle.parameter)];
        break;
      case AngleSource::scaled_input:
        angle = names[static_cast<std::size_t>(op.angle.parameter)] + " * " +
                inputs[static_cast<std::size_t>(op.angle.input)];
        break;
    }
    out += statement(op, angle);
  }
  return out + measurement(QasmVersion::qasm3);
}

}  // namespace pqrl::quantum
