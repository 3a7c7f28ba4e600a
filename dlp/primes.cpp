#include "pqrl/dlp/primes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "pqrl/dlp/montgomery.hpp"
#include "pqrl/dlp/primality.hpp"

namespace pqrl::dlp {

namespace {

constexpr long max_bits = 16384;
// From this size on safe primes come from the windowed sieve (q ≥ 2^38 is then far
// above every sieving prime, so the sieve never strikes q itself).
constexpr long sieve_min_bits = 40;

// A sieving prime ℓ ≥ 5 and 6^{-1} mod ℓ.
struct SievePrime {
  std::uint64_t prime;
  std::uint64_t inverse_of_6;
};

// The primes in [5, bound) with the inverse of 6 modulo each (Eratosthenes).
std::vector<SievePrime> sieving_primes(std::uint64_t bound) {
  std::vector<unsigned char> composite(bound, 0);
  std::vector<SievePrime> result;
  for (std::uint64_t i = 2; i < bound; ++i) {
    if (composite[i]) continue;
    for (std::uint64_t j = i * i; j < bound; j += i) composite[j] = 1;
    if (i >= 5)
      result.push_back({i, detail::pow_mod_u64(6, i - 2, i)});  // Fermat: 6^(ℓ−2) = 6^{-1}
  }
  return result;
}

long bits_of(std::uint64_t v) { return v == 0 ? 0 : 64 - __builtin_clzll(v); }

// A prime in [low, high] (2 ≤ low ≤ high < 2^64): a uniform start, then the next
// prime upwards, wrapping to `low`; nullopt when the interval holds none.
std::optional<std::uint64_t> random_prime_in(std::uint64_t low, std::uint64_t high, Rng& rng) {
  const std::uint64_t start = low + uniform_below(rng, high - low + 1);
  for (std::uint64_t c = start; c <= high; ++c) {
    if (is_prime_u64(c)) return c;
  }
  for (std::uint64_t c = low; c < start; ++c) {
    if (is_prime_u64(c)) return c;
  }
  return std::nullopt;
}

// Our own safe-prime search for small sizes: uniform q of bits − 1 bits.
PrimeWithFactorization small_safe_prime(long bits, Rng& rng) {
  while (true) {
    BigInt q = random_bits_exact(rng, bits - 1);
    if (bits - 1 > 2) NTL::SetBit(q, 0);  // q odd (q = 2 only for p = 5)
    // Cheap sieve: for p = 2q + 1 > 7 both q and 2q + 1 must avoid 3, so q ≡ 2 (mod 3).
    if (bits > 4 && NTL::rem(q, 3L) != 2) continue;
    const BigInt p = 2 * q + 1;
    if (!is_prime(q) || !is_prime(p)) continue;
    if (q == 2) return {p, {{BigInt(2), 2}}};  // p = 5: p − 1 = 2^2
    return {p, {{BigInt(2), 1}, {q, 1}}};
  }
}

}  // namespace

BigInt random_prime(long bits, Rng& rng) {
  if (bits < 2 || bits > max_bits) {
    throw std::invalid_argument(
        fmt::format("random_prime: bits {} outside [2, {}]", bits, max_bits));
  }
  while (true) {
    BigInt candidate = random_bits_exact(rng, bits);
    if (bits > 2) NTL::SetBit(candidate, 0);
    if (is_prime(candidate)) return candidate;
  }
}

PrimeWithFactorization random_safe_prime(long bits, Rng& rng) {
  if (bits < 3 || bits > max_bits) {
    throw std::invalid_argument(
        fmt::format("random_safe_prime: bits {} outside [3, {}]", bits, max_bits));
  }
  if (bits < sieve_min_bits) return small_safe_prime(bits, rng);
  // Candidates q ≡ 5 (mod 6) (q odd, and q ≢ 1 mod 3 so that 3 ∤ 2q + 1) in a window
  // q_i = q0 + 6i after a random start q0 of bits − 1 bits. One remainder per
  // sieving prime ℓ per window strikes every i with ℓ | q_i or ℓ | 2q_i + 1: much
  // deeper sieving than per-candidate trial division, so far fewer candidates
  // reach the modular exponentiations.
  const long q_bits = bits - 1;
  // Sieving costs a remainder (∝ bits) per prime per window, a saved candidate a modular
  // exponentiation (∝ bits³): the bound grows as bits³ (2^18 at 512 bits, 2^24 at 2048).
  const std::uint64_t b = static_cast<std::uint64_t>(bits);
  const std::uint64_t sieve_bound = std::clamp<std::uint64_t>(b * b * b / 512, 1U << 10, 1U << 24);
  const std::uint64_t window =
      std::clamp<std::uint64_t>(static_cast<std::uint64_t>(bits * bits / 16), 1U << 12, 1U << 18);
  const std::vector<SievePrime> sieve = sieving_primes(sieve_bound);
  std::vector<unsigned char> struck(window);
  const BigInt two(2);
  while (true) {
    BigInt q0 = random_bits_exact(rng, q_bits);
    q0 += (5 - NTL::rem(q0, 6L) + 6) % 6;
    if (NTL::NumBits(q0 + 6 * static_cast<long>(window)) != q_bits)
      continue;  // stay within bits − 1 bits
    std::fill(struck.begin(), struck.end(), 0);
    for (const SievePrime& sp : sieve) {
      const std::uint64_t l = sp.prime;
      const std::uint64_t r = static_cast<std::uint64_t>(NTL::rem(q0, static_cast<long>(l)));
      // q_i ≡ r + 6i (mod ℓ): ℓ | q_i at i ≡ −r/6, ℓ | 2q_i + 1 at i ≡ ((ℓ−1)/2 − r)/6.
      const std::uint64_t first[2] = {(l - r) % l * sp.inverse_of_6 % l,
                                      ((l - 1) / 2 + l - r) % l * sp.inverse_of_6 % l};
      for (const std::uint64_t start : first) {
        for (std::uint64_t i = start; i < window; i += l) struck[i] = 1;
      }
    }
    for (std::uint64_t i = 0; i < window; ++i) {
      if (struck[i]) continue;
      const BigInt q = q0 + 6 * static_cast<long>(i);
      if (!is_strong_probable_prime(q, two)) continue;
      const BigInt p = 2 * q + 1;
      if (NTL::PowerMod(two, p - 1, p) != 1) continue;  // Fermat to base 2
      // Both pass base 2; BPSW on both settles it.
      if (is_prime(q) && is_prime(p)) return {p, {{BigInt(2), 1}, {q, 1}}};
    }
  }
}

PrimeWithFactorization random_smooth_prime(long bits, std::uint64_t smoothness_bound, Rng& rng) {
  if (smoothness_bound < 16 || smoothness_bound >= (std::uint64_t{1} << 63)) {
    throw std::invalid_argument(fmt::format(
        "random_smooth_prime: smoothness bound {} outside [16, 2^63)", smoothness_bound));
  }
  const long bound_bits = bits_of(smoothness_bound);
  if (bits < bound_bits + 2 || bits > 4096) {
    throw std::invalid_argument(
        fmt::format("random_smooth_prime: bits {} outside [{}, 4096] for smoothness bound {}", bits,
                    bound_bits + 2, smoothness_bound));
  }
  const std::uint64_t largest = smoothness_bound - 1;  // prime factors are < bound
  const BigInt p_low = NTL::power2_ZZ(bits - 1);       // p ∈ [2^(bits−1), 2^bits − 1]
  const BigInt p_high = NTL::power2_ZZ(bits) - 1;
  while (true) {
    std::vector<std::uint64_t> factors;
    BigInt m(2);
    while (NTL::NumBits(m) + bound_bits < bits) {
      const std::uint64_t q = *random_prime_in(2, largest, rng);
      m *= from_u64(q);
      factors.push_back(q);
    }
    // The last factor r: p = m·r + 1 must have exactly `bits` bits and r < bound.
    BigInt low;
    BigInt high;
    bool feasible = true;
    while (true) {
      low = (p_low - 1 + m - 1) / m;  // ⌈(2^(bits−1) − 1)/m⌉
      high = (p_high - 1) / m;
      if (low < 2) low = 2;
      if (high > from_u64(largest)) high = from_u64(largest);
      if (low <= high) break;
      if (low <= from_u64(largest)) {  // m is too large for any last factor: start again
        feasible = false;
        break;
      }
      // m is too small for one more factor below the bound: add a smaller one
      // (q < low keeps m·q·r + 1 below 2^bits for some r ≥ 2).
      const std::uint64_t q =
          *random_prime_in(2, std::min<std::uint64_t>(largest, to_u64(low) - 1), rng);
      m *= from_u64(q);
      factors.push_back(q);
    }
    if (!feasible) continue;
    const auto r = random_prime_in(to_u64(low), to_u64(high), rng);
    if (!r) continue;
    const BigInt p = m * from_u64(*r) + 1;
    if (!is_prime(p)) continue;
    factors.push_back(*r);
    std::map<std::uint64_t, long> counts;
    counts[2] = 1;
    for (const std::uint64_t q : factors) ++counts[q];
    Factorization p_minus_1;
    for (const auto& [q, e] : counts) p_minus_1.push_back({from_u64(q), e});
    return {p, p_minus_1};
  }
}

}  // namespace pqrl::dlp
