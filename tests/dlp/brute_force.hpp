#pragma once
// Brute-force oracles for the dlp tests: plain loops over machine integers that
// share no code with dlp/, so agreement with them is evidence, not tautology.
#include <cstdint>
#include <optional>
#include <vector>

namespace pqrl::dlp::testing {

inline bool brute_is_prime(std::uint64_t n) {
  if (n < 2) return false;
  for (std::uint64_t d = 2; d * d <= n; ++d) {
    if (n % d == 0) return false;
  }
  return true;
}

inline std::vector<std::uint64_t> primes_below(std::uint64_t bound) {
  std::vector<std::uint64_t> result;
  for (std::uint64_t n = 2; n < bound; ++n) {
    if (brute_is_prime(n)) result.push_back(n);
  }
  return result;
}

// Multiplicative order of x mod p by stepping through its powers.
inline std::uint64_t brute_order(std::uint64_t x, std::uint64_t p) {
  std::uint64_t k = 1;
  std::uint64_t y = x % p;
  while (y != 1) {
    y = y * x % p;
    ++k;
  }
  return k;
}

// The least y ≥ 0 with g^y ≡ x (mod p), by enumeration; nullopt if none.
inline std::optional<std::uint64_t> brute_log(std::uint64_t g, std::uint64_t x, std::uint64_t p) {
  std::uint64_t y = 1 % p;
  for (std::uint64_t k = 0; k < p; ++k) {
    if (y == x % p) return k;
    y = y * g % p;
  }
  return std::nullopt;
}

}  // namespace pqrl::dlp::testing
