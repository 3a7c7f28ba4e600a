#pragma once
/// \file
/// Simulator: the workspace that runs one Circuit. It owns the circuit, the bound
/// angles (θ, cos θ/2, sin θ/2 per op) and the output state, all allocated once.
/// bind_parameters() and bind_input() recompute only the sines and cosines that
/// depend on what changed (parameter angles on new parameters; encoding angles
/// p[k]·s[j] on either), so the forward pass and the adjoint pass never call a
/// trigonometric function. No allocation after construction.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/euler_fusion.hpp"
#include "pqrl/quantum/fusion.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// How a Simulator runs its circuit. The default is op by op (the bit-for-bit path
/// every promised result uses); fusion_qubits = k in [2, max_fusion_qubits] runs the
/// circuit as a FusionPlan of dense k-qubit blocks and diagonal runs instead (equal to
/// rounding, fewer passes; worth it from about 8 qubits, see quantum/README.md).
struct SimulatorOptions {
  /// 0: op by op; k ≥ 2: fused into blocks of at most k qubits.
  int fusion_qubits = 0;
  /// Threads, threshold and kernels of the fused path.
  FusedExecution execution;
  /// With fusion_qubits = k ≥ 2: run the forward pass as an EulerProgram (real Ry blocks
  /// of at most k qubits between diagonal passes; see euler_fusion.hpp); the adjoint
  /// pass walks the same passes back (EulerProgram::backward).
  bool euler = false;
};

/// Smallest circuit for which fastest_options() runs the Euler pass. Measured on the
/// layered ansatz (bench_quantum, one core): the Euler forward + adjoint gradient is as
/// fast as op by op at 6 qubits and faster from 7 (2.2× at 8, 4× at 10); the Euler forward
/// alone breaks even at 8. Below, rebuilding its tables costs more than the passes save.
constexpr int euler_min_qubits = 8;

/// The fastest measured way to run an n-qubit circuit when results equal to rounding are
/// enough (not the same bits as op by op): op by op below euler_min_qubits, else the
/// Euler pass with blocks of 2 qubits (k = 3 and 4 were slower at every size, forward and
/// gradient) and `threads` threads from FusedExecution's thread_min_qubits. Throws
/// std::invalid_argument for num_qubits outside [1, 30] or threads < 1.
SimulatorOptions fastest_options(int num_qubits, int threads = 1);

/// Runs a circuit on |0…0> with bound parameters and input.
class Simulator {
 public:
  /// One pass over the state: op `op` alone, or (fused = true) ops `op` = Ry and
  /// `op + 1` = Rz on the same qubit, applied pair by pair in one pass (the same
  /// arithmetic per amplitude as two passes, so the same bits; half the memory traffic).
  struct Step {
    std::uint32_t op;
    bool fused;
  };

  /// Takes the circuit and allocates every workspace. A circuit without
  /// trainable angles (or without encoding gates) counts as bound for them.
  explicit Simulator(Circuit circuit);
  /// As above, run as `options` say; throws std::invalid_argument for a fusion size
  /// outside {0} ∪ [2, max_fusion_qubits] or threads < 1.
  Simulator(Circuit circuit, SimulatorOptions options);

  /// The circuit being simulated.
  const Circuit& circuit() const noexcept { return circuit_; }
  /// Number of qubits.
  int num_qubits() const noexcept { return circuit_.num_qubits(); }

  /// Binds the trainable parameters p (length circuit().num_parameters(), else
  /// std::invalid_argument). Recomputes sin/cos of the angles that use p.
  void bind_parameters(std::span<const double> parameters);
  /// Binds the input s (length circuit().input_dim(), else std::invalid_argument).
  void bind_input(std::span<const double> input);

  /// state() = U(p, s)|0…0>. Throws std::logic_error when parameters or input are
  /// needed but were never bound.
  void run();
  /// As run(), with the angle of op `op` shifted by `shift` radians (parameter
  /// shift); the bound angles are left unchanged. Throws std::out_of_range for a
  /// bad op index, std::invalid_argument when that op is not a rotation.
  void run_shifted(std::size_t op, double shift);

  /// The state after the last run().
  const StateVector& state() const noexcept { return state_; }
  /// The bound parameters (empty before bind_parameters()).
  std::span<const double> parameters() const noexcept { return parameters_; }
  /// The bound input.
  std::span<const double> input() const noexcept { return input_; }
  /// Bound angle θ of op k (0 for fixed gates); unchecked.
  double angle(std::size_t k) const noexcept { return angle_[k]; }
  /// cos(θ_k / 2); unchecked.
  double cos_half(std::size_t k) const noexcept { return cos_[k]; }
  /// sin(θ_k / 2); unchecked.
  double sin_half(std::size_t k) const noexcept { return sin_[k]; }

  /// The passes of run() op by op, in order (built once from the circuit).
  const std::vector<Step>& steps() const noexcept { return steps_; }
  /// The fused program, prepared for the bound angles (the adjoint pass walks its
  /// blocks unless the Euler pass runs), or nullptr when running op by op. With the
  /// Euler forward pass it is prepared here, on first use after a run, since run()
  /// itself does not need it.
  const FusedProgram* fused() const noexcept;
  /// The Euler program run() uses, or nullptr.
  const EulerProgram* euler() const noexcept { return euler_ ? &*euler_ : nullptr; }

  /// Applies op k of the circuit to `amplitudes` (forward) or its inverse (inverse =
  /// true), with the bound angle; unchecked: 2^(n+1) interleaved doubles, 16-byte
  /// aligned, as StateVector::real_data() gives.
  void apply_op(std::size_t k, double* amplitudes, bool inverse) const noexcept;

 private:
  void check_bound(const char* where) const;
  void run_steps();

  Circuit circuit_;
  std::vector<Step> steps_;
  StateVector state_;
  std::vector<double> angle_, cos_, sin_;
  std::vector<std::uint32_t> parameter_ops_, scaled_ops_;
  std::vector<double> parameters_, input_;
  bool parameters_bound_, input_bound_;
  // mutable: prepared lazily by fused() after an Euler run (see there).
  mutable std::optional<FusedProgram> fused_;
  mutable bool fused_stale_ = false;
  std::optional<EulerProgram> euler_;
};

}  // namespace pqrl::quantum
