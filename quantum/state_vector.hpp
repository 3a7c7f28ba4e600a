#pragma once
/// \file
/// StateVector: the amplitudes of an n-qubit pure state, a small value type over
/// Eigen::VectorXcd. Qubit order is big-endian as in Cirq: qubit 0 is the most
/// significant bit of the basis-state index, so for 2 qubits index 2 is |10>.

#include <Eigen/Core>

#include <complex>
#include <cstdint>
#include <span>

namespace pqrl::quantum {

/// Largest number of qubits a StateVector accepts (2^30 amplitudes = 16 GiB).
constexpr int max_qubits = 30;

/// Bit position (from the least significant bit) of `qubit` in a basis-state index
/// of an n-qubit register: big-endian, qubit 0 is bit n-1.
constexpr unsigned bit_of(int num_qubits, int qubit) noexcept {
  return static_cast<unsigned>(num_qubits - 1 - qubit);
}

/// Pure state of n qubits, 1 <= n <= max_qubits; 2^n complex amplitudes.
class StateVector {
 public:
  /// |0…0> on `num_qubits` qubits; throws std::invalid_argument outside [1, max_qubits].
  explicit StateVector(int num_qubits);

  /// A state with the given amplitudes (not renormalised); throws
  /// std::invalid_argument unless the length is 2^n with 1 <= n <= max_qubits.
  static StateVector from_amplitudes(const Eigen::VectorXcd& amplitudes);

  /// Number of qubits n.
  int num_qubits() const noexcept { return num_qubits_; }
  /// Number of amplitudes 2^n.
  std::uint64_t dimension() const noexcept {
    return static_cast<std::uint64_t>(amplitudes_.size());
  }
  /// The amplitudes, index = basis state in big-endian order.
  const Eigen::VectorXcd& amplitudes() const noexcept { return amplitudes_; }
  /// Mutable raw view for the kernels (length 2^n).
  std::span<std::complex<double>> span() noexcept {
    return {amplitudes_.data(), static_cast<std::size_t>(amplitudes_.size())};
  }
  /// Read-only raw view (length 2^n).
  std::span<const std::complex<double>> span() const noexcept {
    return {amplitudes_.data(), static_cast<std::size_t>(amplitudes_.size())};
  }
  /// Interleaved (re, im) doubles, length 2^(n+1), for the kernels.
  double* real_data() noexcept { return reinterpret_cast<double*>(amplitudes_.data()); }
  /// Read-only interleaved (re, im) doubles.
  const double* real_data() const noexcept {
    return reinterpret_cast<const double*>(amplitudes_.data());
  }

  /// Resets to |0…0> without reallocating.
  void set_zero_state() noexcept;
  /// Copies the amplitudes of `other` (same number of qubits) without reallocating;
  /// throws std::invalid_argument on a size mismatch.
  void assign(const StateVector& other);
  /// Σ |amplitude|².
  double norm_squared() const noexcept;
  /// |<index|ψ>|²; throws std::out_of_range for index >= 2^n.
  double probability(std::uint64_t index) const;
  /// Writes |amplitude_i|² for every i into `out` (resized to 2^n).
  void probabilities(Eigen::VectorXd& out) const;

 private:
  StateVector(int num_qubits, Eigen::VectorXcd amplitudes);
  int num_qubits_;
  Eigen::VectorXcd amplitudes_;
};

}  // namespace pqrl::quantum
