#pragma once
/// \file
/// Observables diagonal in the computational basis: weighted sums of Pauli-Z
/// strings and projectors on sets of basis states. Both are stored as their
/// diagonal (2^n reals), which is all the expectation, the adjoint pass
/// (λ = M|ψ>) and shot estimates need.

#include <Eigen/Core>

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// Bit mask of the Pauli-Z string Z_{q1} Z_{q2} … in the big-endian index order,
/// so <i|Z…Z|i> = (-1)^popcount(i & mask). Throws std::invalid_argument for a
/// qubit outside [0, num_qubits) or a repeated qubit.
std::uint64_t z_mask(int num_qubits, std::span<const int> qubits);

/// (-1)^popcount(index & mask): the eigenvalue of a Z string on a basis state.
inline double z_sign(std::uint64_t index, std::uint64_t mask) noexcept {
  return (std::popcount(index & mask) & 1) ? -1.0 : 1.0;
}

/// One term coefficient · Z_{qubits} (an empty qubit list is the identity).
struct ZTerm {
  double coefficient = 1.0;
  std::vector<int> qubits;
};

/// A diagonal observable M = diag(m_0, …, m_{2^n - 1}).
class DiagonalObservable {
 public:
  /// Σ_t coefficient_t · Z_{qubits_t}; throws std::invalid_argument for bad qubits.
  static DiagonalObservable z_sum(int num_qubits, std::span<const ZTerm> terms);
  /// Projector on the given basis states (each once, each < 2^n; else std::invalid_argument).
  static DiagonalObservable projector(int num_qubits, std::span<const std::uint64_t> basis_states);
  /// M from its diagonal (length 2^n with 1 <= n <= max_qubits; else std::invalid_argument).
  static DiagonalObservable from_diagonal(const Eigen::VectorXd& diagonal);

  /// Number of qubits.
  int num_qubits() const noexcept { return num_qubits_; }
  /// The diagonal, length 2^n.
  const Eigen::VectorXd& diagonal() const noexcept { return diagonal_; }
  /// Raw view of the diagonal.
  std::span<const double> span() const noexcept {
    return {diagonal_.data(), static_cast<std::size_t>(diagonal_.size())};
  }
  /// Largest |m_i| (the operator norm ||M||).
  double norm() const noexcept { return diagonal_.cwiseAbs().maxCoeff(); }
  /// <ψ|M|ψ>; throws std::invalid_argument on a qubit-count mismatch.
  double expectation(const StateVector& state) const;

 private:
  DiagonalObservable(int num_qubits, Eigen::VectorXd diagonal);
  int num_qubits_;
  Eigen::VectorXd diagonal_;
};

/// Σ_i m_i |ψ_i|² for a diagonal of length state.dimension(); unchecked.
double expectation_diagonal(const StateVector& state, std::span<const double> diagonal) noexcept;

/// <ψ|Z-string|ψ> computed on the fly from the mask (no diagonal stored); unchecked.
double expectation_z(const StateVector& state, std::uint64_t mask) noexcept;

}  // namespace pqrl::quantum
