#pragma once
/// \file
/// Exact noisy evolution for n ≤ 10 qubits: the density matrix ρ (2^n × 2^n complex),
/// ρ → UρU† per gate and each channel of a NoiseModel as its Kraus sum Σ_k K_k ρ K_k†,
/// applied where noise.hpp says (after every gate). Expectations of diagonal
/// observables read the diagonal, with readout error as a classical confusion of it.
///
/// Why this layout: ρ is stored row-major as a 2n-qubit "state" (index = row·2^n +
/// col, the row's bits above the column's), so a gate is the same kernel applied twice
/// (kernels::apply_gate): U on the row bits and conj(U) on the column bits, since
/// vec(UρU†) = (U ⊗ conj(U)) vec(ρ). conj(R_P(θ)) = R_P(-θ) for P = X, Z and Z⊗Z,
/// Ry is real, and Y = iXZ gives YρY† = (XZ)ρ(XZ)†, so no new kernel is needed.
/// The depolarizing Kraus sums are applied in closed form, block by block:
/// Σ_{P ≠ I} PρP = d·tr_q(ρ)⊗I - ρ (d = 2 for one qubit, 4 for two), and amplitude
/// damping as its 2×2 block map; tests check both against the explicit Kraus sums.

#include <Eigen/Core>

#include <complex>
#include <cstdint>
#include <span>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/noise.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// Largest circuit DensityMatrixSimulator accepts (4^10 entries = 16 MiB).
constexpr int max_density_qubits = 10;

/// Runs a circuit under a NoiseModel exactly, on the density matrix.
class DensityMatrixSimulator {
 public:
  /// Allocates ρ; throws std::invalid_argument for more than max_density_qubits qubits
  /// or a probability of `noise` outside [0, 1].
  DensityMatrixSimulator(Circuit circuit, NoiseModel noise);

  /// The circuit.
  const Circuit& circuit() const noexcept { return simulator_.circuit(); }
  /// Number of qubits n.
  int num_qubits() const noexcept { return simulator_.num_qubits(); }
  /// The noise model.
  const NoiseModel& noise() const noexcept { return noise_; }
  /// Binds the trainable parameters (as Simulator::bind_parameters).
  void bind_parameters(std::span<const double> parameters);
  /// Binds the input (as Simulator::bind_input).
  void bind_input(std::span<const double> input);

  /// ρ = the circuit under the noise applied to |0…0⟩⟨0…0| (before readout). Throws
  /// std::logic_error when parameters or input were never bound.
  void run();
  /// ρ[row, col] after the last run(); unchecked indices (< 2^n).
  std::complex<double> element(std::uint64_t row, std::uint64_t col) const noexcept {
    return rho_.amplitudes()[static_cast<Eigen::Index>((row << num_qubits()) | col)];
  }
  /// ρ as a dense matrix (a copy).
  Eigen::MatrixXcd matrix() const;
  /// The measured distribution: diag(ρ) through the readout confusion.
  Eigen::VectorXd probabilities() const;
  /// Σ_i P(read i)·m_i with readout error; throws std::invalid_argument on a
  /// qubit-count mismatch.
  double expectation(const DiagonalObservable& observable) const;

 private:
  void depolarize1(unsigned b) noexcept;
  void depolarize2(unsigned b0, unsigned b1) noexcept;
  void damp(unsigned b) noexcept;

  Simulator simulator_;
  NoiseModel noise_;
  StateVector rho_;  // 2n qubits: index row·2^n + col
  bool parameters_bound_, input_bound_;
};

}  // namespace pqrl::quantum
