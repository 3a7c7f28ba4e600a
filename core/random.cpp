#include "pqrl/core/random.hpp"

#include "pqrl/core/int128.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pqrl {

Rng::Rng(std::uint64_t seed) noexcept {
  std::uint64_t sm = seed;
  for (auto& word : s_) word = splitmix64(sm);
}

Rng Rng::from_state(const std::array<std::uint64_t, 4>& state) {
  if (state[0] == 0 && state[1] == 0 && state[2] == 0 && state[3] == 0) {
    throw std::invalid_argument(
        "random generator: the all-zero state is not a valid xoshiro256** state");
  }
  Rng rng;
  rng.s_ = state;
  return rng;
}

std::uint64_t uniform_below(Rng& rng, std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("uniform_below: n must be positive, got 0");
  // Lemire, "Fast random integer generation in an interval" (2019).
  uint128 m = static_cast<uint128>(rng()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<uint128>(rng()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

double standard_normal(Rng& rng) noexcept {
  // 1 - u lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

int sample_categorical(Rng& rng, std::span<const double> probabilities) {
  if (probabilities.empty()) {
    throw std::invalid_argument("sample_categorical: empty probability vector");
  }
  const double u = uniform01(rng);
  double cumulative = 0.0;
  const int last = static_cast<int>(probabilities.size()) - 1;
  for (int i = 0; i < last; ++i) {
    cumulative += probabilities[static_cast<std::size_t>(i)];
    if (u < cumulative) return i;
  }
  return last;
}

}  // namespace pqrl
