#include "pqrl/quantum/state_vector.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace pqrl::quantum {

StateVector::StateVector(int num_qubits) : num_qubits_(num_qubits) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("state vector: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  amplitudes_ = Eigen::VectorXcd::Zero(Eigen::Index{1} << num_qubits);
  amplitudes_[0] = 1.0;
}

StateVector::StateVector(int num_qubits, Eigen::VectorXcd amplitudes)
    : num_qubits_(num_qubits), amplitudes_(std::move(amplitudes)) {}

StateVector StateVector::from_amplitudes(const Eigen::VectorXcd& amplitudes) {
  const auto size = static_cast<std::uint64_t>(amplitudes.size());
  int n = 0;
  while (n <= max_qubits && (std::uint64_t{1} << n) < size) ++n;
  if (size < 2 || n > max_qubits || (std::uint64_t{1} << n) != size) {
    throw std::invalid_argument(
        fmt::format("state vector: length {} is not 2^n with 1 <= n <= {}", size, max_qubits));
  }
  return StateVector(n, amplitudes);
}

void StateVector::set_zero_state() noexcept {
  amplitudes_.setZero();
  amplitudes_[0] = 1.0;
}

void StateVector::assign(const StateVector& other) {
  if (other.num_qubits_ != num_qubits_) {
    throw std::invalid_argument(fmt::format("state vector: {} qubits into a {}-qubit state",
                                            other.num_qubits_, num_qubits_));
  }
  amplitudes_ = other.amplitudes_;
}

double StateVector::norm_squared() const noexcept { return amplitudes_.squaredNorm(); }

double StateVector::probability(std::uint64_t index) const {
  if (index >= dimension()) {
    throw std::out_of_range(
        fmt::format("state vector: index {} outside [0, {})", index, dimension()));
  }
  return std::norm(amplitudes_[static_cast<Eigen::Index>(index)]);
}

void StateVector::probabilities(Eigen::VectorXd& out) const { out = amplitudes_.cwiseAbs2(); }

}  // namespace pqrl::quantum
