#pragma once
/// \file
/// Finite shots: R measurements of all qubits in the computational basis, drawn
/// from |<i|ψ>|² with the project's seeded Rng (inverse-CDF sampling, so the same
/// seed gives the same outcomes everywhere), and estimates of diagonal
/// observables from them: <M>~ = (1/R) Σ_r m_{i_r}, an unbiased estimate with
/// variance (<M²> - <M>²)/R.

#include <cstdint>
#include <span>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// Reusable sampler (holds a 2^n cumulative table).
class ShotSampler {
 public:
  /// Allocates the table; throws std::invalid_argument outside [1, max_qubits].
  explicit ShotSampler(int num_qubits);

  /// Draws `shots` basis-state outcomes of `state` into `outcomes` (resized).
  /// Throws std::invalid_argument for shots < 1, a qubit-count mismatch or a zero state.
  void sample(const StateVector& state, int shots, Rng& rng, std::vector<std::uint64_t>& outcomes);

 private:
  int num_qubits_;
  std::vector<double> cdf_;
};

/// (1/R) Σ_r diagonal[outcome_r]; throws std::invalid_argument for no outcomes
/// or an outcome outside the diagonal.
double estimate_diagonal(std::span<const std::uint64_t> outcomes, std::span<const double> diagonal);

}  // namespace pqrl::quantum
