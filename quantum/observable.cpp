#include "pqrl/quantum/observable.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace pqrl::quantum {

std::uint64_t z_mask(int num_qubits, std::span<const int> qubits) {
  std::uint64_t mask = 0;
  for (const int q : qubits) {
    if (q < 0 || q >= num_qubits) {
      throw std::invalid_argument(fmt::format("z_mask: qubit {} outside [0, {})", q, num_qubits));
    }
    const std::uint64_t bit = std::uint64_t{1} << bit_of(num_qubits, q);
    if (mask & bit) throw std::invalid_argument(fmt::format("z_mask: qubit {} repeated", q));
    mask |= bit;
  }
  return mask;
}

DiagonalObservable::DiagonalObservable(int num_qubits, Eigen::VectorXd diagonal)
    : num_qubits_(num_qubits), diagonal_(std::move(diagonal)) {}

DiagonalObservable DiagonalObservable::z_sum(int num_qubits, std::span<const ZTerm> terms) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("observable: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  const std::uint64_t dim = std::uint64_t{1} << num_qubits;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dim));
  for (const auto& term : terms) {
    const std::uint64_t mask = z_mask(num_qubits, term.qubits);
    for (std::uint64_t i = 0; i < dim; ++i)
      diagonal[static_cast<Eigen::Index>(i)] += term.coefficient * z_sign(i, mask);
  }
  return DiagonalObservable(num_qubits, std::move(diagonal));
}

DiagonalObservable DiagonalObservable::projector(int num_qubits,
                                                 std::span<const std::uint64_t> basis_states) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("observable: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  const std::uint64_t dim = std::uint64_t{1} << num_qubits;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dim));
  for (const std::uint64_t i : basis_states) {
    if (i >= dim) {
      throw std::invalid_argument(
          fmt::format("observable: basis state {} outside [0, {})", i, dim));
    }
    if (diagonal[static_cast<Eigen::Index>(i)] != 0.0) {
      throw std::invalid_argument(fmt::format("observable: basis state {} repeated", i));
    }
    diagonal[static_cast<Eigen::Index>(i)] = 1.0;
  }
  return DiagonalObservable(num_qubits, std::move(diagonal));
}

DiagonalObservable DiagonalObservable::from_diagonal(const Eigen::VectorXd& diagonal) {
  const auto size = static_cast<std::uint64_t>(diagonal.size());
  int n = 1;
  while (n < max_qubits && (std::uint64_t{1} << n) < size) ++n;
  if ((std::uint64_t{1} << n) != size) {
    throw std::invalid_argument(
        fmt::format("observable: length {} is not 2^n with 1 <= n <= {}", size, max_qubits));
  }
  return DiagonalObservable(n, diagonal);
}

double DiagonalObservable::expectation(const StateVector& state) const {
  if (state.num_qubits() != num_qubits_) {
    throw std::invalid_argument(fmt::format("observable: {}-qubit state, {}-qubit observable",
                                            state.num_qubits(), num_qubits_));
  }
  return expectation_diagonal(state, span());
}

double expectation_diagonal(const StateVector& state, std::span<const double> diagonal) noexcept {
  const double* a = state.real_data();
  double sum = 0.0;
  for (std::size_t i = 0; i < diagonal.size(); ++i)
    sum += diagonal[i] * (a[2 * i] * a[2 * i] + a[2 * i + 1] * a[2 * i + 1]);
  return sum;
}

double expectation_z(const StateVector& state, std::uint64_t mask) noexcept {
  const double* a = state.real_data();
  double sum = 0.0;
  for (std::uint64_t i = 0; i < state.dimension(); ++i) {
    sum += z_sign(i, mask) * (a[2 * i] * a[2 * i] + a[2 * i + 1] * a[2 * i + 1]);
  }
  return sum;
}

}  // namespace pqrl::quantum
