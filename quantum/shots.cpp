#include "pqrl/quantum/shots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace pqrl::quantum {

ShotSampler::ShotSampler(int num_qubits) : num_qubits_(num_qubits) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("shots: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  cdf_.resize(std::size_t{1} << num_qubits);
}

void ShotSampler::sample(const StateVector& state, int shots, Rng& rng,
                         std::vector<std::uint64_t>& outcomes) {
  if (shots < 1) {
    throw std::invalid_argument(fmt::format("shots: {} shots (need >= 1)", shots));
  }
  if (state.num_qubits() != num_qubits_) {
    throw std::invalid_argument(
        fmt::format("shots: {}-qubit state, {}-qubit sampler", state.num_qubits(), num_qubits_));
  }
  const double* a = state.real_data();
  double total = 0.0;
  for (std::size_t i = 0; i < cdf_.size(); ++i) {
    total += a[2 * i] * a[2 * i] + a[2 * i + 1] * a[2 * i + 1];
    cdf_[i] = total;
  }
  if (!(total > 0.0)) throw std::invalid_argument("shots: state has zero norm");
  outcomes.resize(static_cast<std::size_t>(shots));
  for (auto& outcome : outcomes) {
    const double u = uniform01(rng) * total;
    // First index whose cumulative probability exceeds u; the last index absorbs rounding.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    outcome = static_cast<std::uint64_t>(
        std::min<std::ptrdiff_t>(it - cdf_.begin(), static_cast<std::ptrdiff_t>(cdf_.size()) - 1));
  }
}

double estimate_diagonal(std::span<const std::uint64_t> outcomes,
                         std::span<const double> diagonal) {
  if (outcomes.empty()) throw std::invalid_argument("estimate_diagonal: no outcomes");
  double sum = 0.0;
  for (const std::uint64_t i : outcomes) {
    if (i >= diagonal.size()) {
      throw std::invalid_argument(
          fmt::format("estimate_diagonal: outcome {} outside [0, {})", i, diagonal.size()));
    }
    sum += diagonal[i];
  }
  return sum / static_cast<double>(outcomes.size());
}

}  // namespace pqrl::quantum
