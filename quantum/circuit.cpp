#include "pqrl/quantum/circuit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

const char* gate_name(Gate gate) noexcept {
  switch (gate) {
    case Gate::h:
      return "h";
    case Gate::x:
      return "x";
    case Gate::y:
      return "y";
    case Gate::z:
      return "z";
    case Gate::rx:
      return "rx";
    case Gate::ry:
      return "ry";
    case Gate::rz:
      return "rz";
    case Gate::cz:
      return "cz";
    case Gate::cnot:
      return "cnot";
    case Gate::rzz:
      return "rzz";
  }
  return "?";
}

std::string describe(const Op& op) {
  std::string text = fmt::format("{} q{}", gate_name(op.gate), op.qubit0);
  if (is_two_qubit(op.gate)) text += fmt::format(" q{}", op.qubit1);
  switch (op.angle.source) {
    case AngleSource::none:
      break;
    case AngleSource::constant:
      text += fmt::format(" {}", op.angle.constant);
      break;
    case AngleSource::parameter:
      text += fmt::format(" p[{}]", op.angle.parameter);
      break;
    case AngleSource::scaled_input:
      text += fmt::format(" p[{}]*s[{}]", op.angle.parameter, op.angle.input);
      break;
  }
  return text;
}

Circuit::Circuit(int num_qubits, int num_parameters, int input_dim)
    : num_qubits_(num_qubits), num_parameters_(num_parameters), input_dim_(input_dim) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("circuit: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  if (num_parameters < 0 || input_dim < 0) {
    throw std::invalid_argument(fmt::format("circuit: negative sizes ({} parameters, input {})",
                                            num_parameters, input_dim));
  }
}

void Circuit::add(const Op& op) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(fmt::format("circuit: op '{}' {}", describe(op), why));
  };
  const auto in_range = [&](int q) { return q >= 0 && q < num_qubits_; };
  if (!in_range(op.qubit0))
    fail(fmt::format("has qubit {} outside [0, {})", op.qubit0, num_qubits_));
  if (is_two_qubit(op.gate)) {
    if (!in_range(op.qubit1))
      fail(fmt::format("has qubit {} outside [0, {})", op.qubit1, num_qubits_));
    if (op.qubit0 == op.qubit1) fail("acts twice on one qubit");
  } else if (op.qubit1 != -1) {
    fail("is a one-qubit gate with a second qubit");
  }
  const bool rotation = is_rotation(op.gate);
  if (rotation && op.angle.source == AngleSource::none) fail("is a rotation without an angle");
  if (!rotation && op.angle.source != AngleSource::none) fail("is a fixed gate with an angle");
  if ((op.angle.source == AngleSource::parameter || op.angle.source == AngleSource::scaled_input) &&
      op.angle.parameter < 0) {
    fail("has a negative parameter index");
  }
  if (op.angle.source == AngleSource::scaled_input && op.angle.input < 0)
    fail("has a negative input index");
  if (op.angle.source == AngleSource::parameter || op.angle.source == AngleSource::scaled_input) {
    num_parameters_ = std::max(num_parameters_, op.angle.parameter + 1);
  }
  if (op.angle.source == AngleSource::scaled_input)
    input_dim_ = std::max(input_dim_, op.angle.input + 1);
  ops_.push_back(op);
}

std::string Circuit::to_string() const {
  std::string text;
  for (const auto& op : ops_) {
    text += describe(op);
    text += '\n';
  }
  return text;
}

}  // namespace pqrl::quantum
