#pragma once
/// \file
/// A circuit is a flat list of plain ops. Each op names a gate, its qubits and,
/// for rotations, where its angle comes from: a constant, a trainable parameter
/// p[k], or a trainable parameter times an input component p[k]·s[j] (the
/// encoding gates Ry(λ·s_j)). The circuit holds no values: binding parameters or
/// inputs happens in a Simulator and never rebuilds the list.
/// Conventions: R_P(θ) = exp(-iθP/2) for P in {X, Y, Z}; Rzz(θ) = exp(-iθ Z⊗Z/2);
/// qubit 0 is the most significant bit of a basis-state index (Cirq order).

#include <cstdint>
#include <string>
#include <vector>

namespace pqrl::quantum {

/// Gate kinds. Rotations: rx, ry, rz, rzz; fixed gates: h, x, y, z, cz, cnot.
enum class Gate : std::uint8_t { h, x, y, z, rx, ry, rz, cz, cnot, rzz };

/// Where a rotation angle comes from.
enum class AngleSource : std::uint8_t {
  none,          ///< fixed gate, no angle
  constant,      ///< θ = constant
  parameter,     ///< θ = p[parameter]
  scaled_input,  ///< θ = p[parameter] · s[input]
};

/// The angle of a rotation, as stored in an Op.
struct Angle {
  AngleSource source = AngleSource::none;
  double constant = 0.0;
  int parameter = -1;
  int input = -1;

  /// θ = value (radians).
  static Angle fixed(double value) { return {AngleSource::constant, value, -1, -1}; }
  /// θ = p[index].
  static Angle trainable(int index) { return {AngleSource::parameter, 0.0, index, -1}; }
  /// θ = p[index] · s[input].
  static Angle scaled_input(int index, int input) {
    return {AngleSource::scaled_input, 0.0, index, input};
  }
};

/// One gate of a circuit. qubit1 is the second qubit of cz/rzz and the target of
/// cnot (qubit0 its control); -1 for single-qubit gates.
struct Op {
  Gate gate = Gate::h;
  int qubit0 = 0;
  int qubit1 = -1;
  Angle angle;
};

/// True for the rotation gates (rx, ry, rz, rzz), which carry an Angle.
constexpr bool is_rotation(Gate gate) noexcept {
  return gate == Gate::rx || gate == Gate::ry || gate == Gate::rz || gate == Gate::rzz;
}

/// True for the two-qubit gates (cz, cnot, rzz).
constexpr bool is_two_qubit(Gate gate) noexcept {
  return gate == Gate::cz || gate == Gate::cnot || gate == Gate::rzz;
}

/// Lower-case gate name ("h", "ry", "rzz", …).
const char* gate_name(Gate gate) noexcept;

/// A flat list of ops on a fixed number of qubits, applied in order to |0…0>.
class Circuit {
 public:
  /// Empty circuit that reads at least `num_parameters` parameters and an input of
  /// at least `input_dim` entries (the sizes grow with the ops added); throws
  /// std::invalid_argument for qubits outside [1, max_qubits] or negative sizes.
  explicit Circuit(int num_qubits, int num_parameters = 0, int input_dim = 0);

  /// Number of qubits.
  int num_qubits() const noexcept { return num_qubits_; }
  /// max(declared size, 1 + the largest parameter index any op uses).
  int num_parameters() const noexcept { return num_parameters_; }
  /// max(declared size, 1 + the largest input index any op uses).
  int input_dim() const noexcept { return input_dim_; }
  /// The ops in application order.
  const std::vector<Op>& ops() const noexcept { return ops_; }
  /// Number of ops.
  std::size_t size() const noexcept { return ops_.size(); }

  /// Appends `op` after checking it: qubits in range and distinct, an angle exactly
  /// for rotations, non-negative indices. Throws std::invalid_argument naming the op.
  void add(const Op& op);
  /// Appends H, X, Y or Z on `qubit`.
  void h(int qubit) { add({Gate::h, qubit, -1, {}}); }
  void x(int qubit) { add({Gate::x, qubit, -1, {}}); }
  void y(int qubit) { add({Gate::y, qubit, -1, {}}); }
  void z(int qubit) { add({Gate::z, qubit, -1, {}}); }
  /// Appends Rx, Ry or Rz(angle) on `qubit`.
  void rx(int qubit, Angle angle) { add({Gate::rx, qubit, -1, angle}); }
  void ry(int qubit, Angle angle) { add({Gate::ry, qubit, -1, angle}); }
  void rz(int qubit, Angle angle) { add({Gate::rz, qubit, -1, angle}); }
  /// Appends CZ on qubits a, b.
  void cz(int a, int b) { add({Gate::cz, a, b, {}}); }
  /// Appends CNOT with `control` and `target`.
  void cnot(int control, int target) { add({Gate::cnot, control, target, {}}); }
  /// Appends Rzz(angle) on qubits a, b.
  void rzz(int a, int b, Angle angle) { add({Gate::rzz, a, b, angle}); }

  /// Human-readable listing, one op per line: "ry q0 p[3]*s[1]", "cz q0 q1".
  std::string to_string() const;

 private:
  int num_qubits_;
  int num_parameters_ = 0;
  int input_dim_ = 0;
  std::vector<Op> ops_;
};

/// One line describing `op` as in Circuit::to_string().
std::string describe(const Op& op);

}  // namespace pqrl::quantum
