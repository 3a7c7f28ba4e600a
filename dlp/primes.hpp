#pragma once
/// \file
/// Seeded prime generation: any prime of B bits, safe primes p = 2q + 1, and
/// primes whose p − 1 is smooth with a known factorization (checkable DLP
/// instances). Every function draws only from the Rng it is given: the same seed
/// gives the same prime.

#include <cstdint>

#include "dlp/bigint.hpp"
#include "dlp/factorization.hpp"
#include "dlp/random.hpp"

namespace pqrl::dlp {

/// A prime p together with the factorization of p − 1.
struct PrimeWithFactorization {
  BigInt p;
  Factorization p_minus_1;
};

/// A uniformly random prime of exactly `bits` bits (2 ≤ bits ≤ 16384, else
/// std::invalid_argument): uniform odd candidates with the top bit set until
/// is_prime accepts one.
BigInt random_prime(long bits, Rng& rng);

/// A safe prime p = 2q + 1 (q prime) of exactly `bits` bits, 3 ≤ bits ≤ 16384
/// (else std::invalid_argument), with p − 1 = 2·q. Below 128 bits: our own
/// search over random q. From 128 bits on: NTL's GenGermainPrime (sieving, fast),
/// with NTL's global generator re-seeded from 256 bits of `rng` immediately before
/// the call, so the result is a function of our seed only (for a given NTL
/// version), never of NTL's prior state; the answer is re-checked with is_prime
/// (BPSW) on both p and q. NTL's generator is left in a state derived from `rng`.
PrimeWithFactorization random_safe_prime(long bits, Rng& rng);

/// A prime p of exactly `bits` bits whose p − 1 has every prime factor below
/// `smoothness_bound`, with that factorization. p − 1 = 2·∏ q_i where the q_i are
/// random primes below the bound, the last one chosen to land in the bit length.
/// Requires 16 ≤ smoothness_bound < 2^63 and bit_length(smoothness_bound) + 2 ≤
/// bits ≤ 4096, else std::invalid_argument.
PrimeWithFactorization random_smooth_prime(long bits, std::uint64_t smoothness_bound, Rng& rng);

}  // namespace pqrl::dlp
