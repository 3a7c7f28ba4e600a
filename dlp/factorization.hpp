#pragma once
/// \file
/// Integer factorization for the group orders p − 1: trial division, then
/// Pollard–Brent rho on what is left, within a stated bound of work; callers that
/// know the factorization (safe and smooth primes) pass it instead.

#include <cstdint>
#include <string>
#include <vector>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::dlp {

/// One prime power q^e of a factorization.
struct PrimePower {
  /// The prime q.
  BigInt prime;
  /// The exponent e ≥ 1.
  long exponent = 0;
  friend bool operator==(const PrimePower&, const PrimePower&) = default;
};

/// A factorization n = ∏ q_i^{e_i}: distinct primes, sorted ascending, every e_i ≥ 1.
/// The factorization of 1 is empty.
using Factorization = std::vector<PrimePower>;

/// How much work factor() may spend before giving up.
struct FactorLimits {
  /// Trial division by every integer candidate below this bound (2, 3, then 6k±1).
  std::uint64_t trial_division_bound = 1U << 16;
  /// Pollard–Brent iterations (one modular multiplication each) allowed per
  /// composite cofactor, summed over its retries with new polynomials.
  std::uint64_t rho_iterations_per_cofactor = std::uint64_t{1} << 26;
};

/// Factors n ≥ 1. Splits off primes below limits.trial_division_bound, then splits
/// each composite cofactor with Pollard–Brent rho (64-bit Montgomery fast path
/// below 2^64). Rho needs about √q iterations to find a prime factor q, so the
/// default bound splits anything whose second-largest prime factor is below
/// about 2^50. Throws std::domain_error for n < 1, and std::domain_error naming
/// the cofactor when a composite cofactor cannot be split within the bound
/// ("... pass the factorization instead"). Deterministic.
Factorization factor(const BigInt& n, const FactorLimits& limits = {});

/// ∏ q^e of a factorization (1 for the empty one).
BigInt product(const Factorization& factorization);

/// Throws std::domain_error unless `factorization` is a valid factorization of n:
/// sorted distinct primes (checked with is_prime), exponents ≥ 1, product n.
/// `who` names the caller in the message.
void check_factorization(const BigInt& n, const Factorization& factorization,
                         const std::string& who);

/// "2^3 * 5 * 7" (or "1" for the empty factorization).
std::string to_string(const Factorization& factorization);

}  // namespace pqrl::dlp
