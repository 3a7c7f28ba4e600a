#pragma once
/// \file
/// Seeded prime generation: any prime of B bits, safe primes p = 2q + 1, and
/// primes whose p − 1 is smooth with a known factorization (checkable DLP
/// instances). Every function draws only from the Rng it is given: the same seed
/// gives the same prime.

#include <cstdint>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/factorization.hpp"

namespace pqrl::dlp {

/// A prime p together with the factorization of p − 1.
struct PrimeWithFactorization {
  /// The prime.
  BigInt p;
  /// The factorization of p − 1, sorted by prime.
  Factorization p_minus_1;
};

/// A uniformly random prime of exactly `bits` bits (2 ≤ bits ≤ 16384, else
/// std::invalid_argument): uniform odd candidates with the top bit set until
/// is_prime accepts one.
BigInt random_prime(long bits, Rng& rng);

/// A safe prime p = 2q + 1 (q prime) of exactly `bits` bits, 3 ≤ bits ≤ 16384
/// (else std::invalid_argument), with p − 1 = 2·q. Below 40 bits: uniform random q
/// until q and 2q + 1 are prime. From 40 bits on: the first survivor in a window
/// q0, q0 + 6, ... after a uniform random start q0 (q ≡ 5 mod 6), sieved at once
/// for ℓ | q and ℓ | 2q + 1 with every prime ℓ < min(bits³/512, 2^24), then strong base-2
/// tests on q and p, and finally BPSW on both. Random, not uniform over safe primes
/// (a safe prime after a long gap is likelier); entirely our own code, so NTL's
/// global generator plays no part.
PrimeWithFactorization random_safe_prime(long bits, Rng& rng);

/// A prime p of exactly `bits` bits whose p − 1 has every prime factor below
/// `smoothness_bound`, with that factorization. p − 1 = 2·∏ q_i where the q_i are
/// random primes below the bound, the last one chosen to land in the bit length.
/// Requires 16 ≤ smoothness_bound < 2^63 and bit_length(smoothness_bound) + 2 ≤
/// bits ≤ 4096, else std::invalid_argument.
PrimeWithFactorization random_smooth_prime(long bits, std::uint64_t smoothness_bound, Rng& rng);

}  // namespace pqrl::dlp
