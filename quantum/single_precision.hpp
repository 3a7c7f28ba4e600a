#pragma once
/// \file
/// SinglePrecisionSimulator: the Euler forward pass (euler_fusion.hpp) on a complex<float>
/// state, for circuits where memory traffic dominates (from about 16 qubits): half the
/// bytes per pass. It plans with the same EulerProgram as the double Euler pass and binds
/// angles exactly as Simulator does (in double); each run recomputes the small per-run
/// tables in double and rounds them once to float, then every pass runs in float.
/// Expectation values are accumulated in double; the state reads back as a double
/// StateVector. Results differ from double by rounding (a state 2-norm error of at most
/// 2·gates·2^-24 in the tests; measured errors in quantum/README.md), so the double paths
/// stay the default everywhere results are promised bit for bit. Threads give the same
/// bits as one thread.

#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/euler_fusion.hpp"
#include "pqrl/quantum/fusion.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// How a SinglePrecisionSimulator runs its circuit.
struct SinglePrecisionOptions {
  /// Real blocks of at most this many qubits, in [2, max_fusion_qubits] (2 is the fastest
  /// at 12–20 qubits, as in double).
  int fusion_qubits = 2;
  /// Threads, threshold, kernels and cache chunks (as for the double Euler pass).
  FusedExecution execution;
};

/// Runs a circuit on |0…0> in single precision with bound parameters and input.
class SinglePrecisionSimulator {
 public:
  /// Takes the circuit and allocates every workspace (2^n complex floats for the state).
  /// Throws std::invalid_argument for a block size outside [2, max_fusion_qubits], threads
  /// outside [1, max_threads] or cache chunks outside [2^1, 2^30].
  explicit SinglePrecisionSimulator(Circuit circuit, SinglePrecisionOptions options = {});

  /// The circuit being simulated.
  const Circuit& circuit() const noexcept { return circuit_; }
  /// Number of qubits.
  int num_qubits() const noexcept { return circuit_.num_qubits(); }

  /// Binds the trainable parameters p (length circuit().num_parameters(), else
  /// std::invalid_argument); the same angles, in double, as Simulator::bind_parameters.
  void bind_parameters(std::span<const double> parameters);
  /// Binds the input s (length circuit().input_dim(), else std::invalid_argument).
  void bind_input(std::span<const double> input);

  /// amplitudes() = U(p, s)|0…0> in single precision. Throws std::logic_error when
  /// parameters or input are needed but were never bound.
  void run();

  /// The 2^n amplitudes of the last run(), complex<float>, big-endian index order.
  std::span<const std::complex<float>> amplitudes() const noexcept { return state_; }
  /// The last run's state converted to double (a new StateVector).
  StateVector state() const;
  /// Writes the last run's state, converted to double, into `out` (same number of
  /// qubits, else std::invalid_argument); no allocation.
  void copy_state(StateVector& out) const;
  /// <ψ|M|ψ> for a diagonal observable, accumulated in double in index order (the same
  /// bits for any thread count); throws std::invalid_argument on a qubit-count mismatch.
  double expectation(const DiagonalObservable& observable) const;
  /// <ψ|Z-string|ψ> for a mask from z_mask(), accumulated in double; unchecked mask.
  double expectation_z(std::uint64_t mask) const noexcept;
  /// Σ |amplitude|², accumulated in double (1 up to the rounding of the float passes).
  double norm_squared() const noexcept;

  /// The Euler program run() applies (its passes(), for counters).
  const EulerProgram& program() const noexcept { return program_; }

 private:
  void check_bound() const;

  Circuit circuit_;
  EulerProgram program_;
  std::vector<std::complex<float>> state_;
  std::vector<double> angle_, cos_, sin_;
  std::vector<std::uint32_t> parameter_ops_, scaled_ops_;
  std::vector<double> parameters_, input_;
  bool parameters_bound_, input_bound_;
};

}  // namespace pqrl::quantum
