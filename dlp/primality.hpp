#pragma once
/// \file
/// Primality testing with no known counterexample.
///
/// Below 2^64 the answer is exact: strong Miller–Rabin to the first 12 prime bases
/// (2, 3, ..., 37), a set proven deterministic for n < 3.18·10^23 (Sorenson &
/// Webster 2015), on the 64-bit Montgomery fast path. Above 2^64 it is the
/// Baillie–PSW test: trial division by the primes below 1000, a strong Fermat test
/// to base 2 and a strong Lucas test with Selfridge's parameters. No BPSW
/// pseudoprime is known; the test rejects every Carmichael number and every strong
/// pseudoprime to the first 13 prime bases (e.g. 3317044064679887385961981, which
/// fools Miller–Rabin with bases 2..37, is caught by the Lucas part).
/// Deterministic: no randomness, the same n always gives the same answer.

#include <cstdint>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::dlp {

/// True iff n is prime (n ≤ 1, including negatives, is not prime). BPSW above 2^64,
/// exact below. Never throws.
bool is_prime(const BigInt& n);

/// Exact primality for a 64-bit word (deterministic Miller–Rabin, bases 2..37).
bool is_prime_u64(std::uint64_t n) noexcept;

/// Strong probable-prime (Miller–Rabin) test of odd n > 3 to base `base`
/// (2 ≤ base ≤ n−2, else std::domain_error). Exposed so tests can show which
/// composites fool which bases.
bool is_strong_probable_prime(const BigInt& n, const BigInt& base);

/// Strong Lucas probable-prime test of odd n > 2 with Selfridge's parameters
/// (first D in 5, −7, 9, −11, ... with Jacobi(D/n) = −1; P = 1, Q = (1−D)/4).
/// Perfect squares are reported composite. Throws std::domain_error for even n or n ≤ 2.
bool is_strong_lucas_probable_prime(const BigInt& n);

}  // namespace pqrl::dlp
