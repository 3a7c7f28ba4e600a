#pragma once
/// \file
/// The multiplicative group Z_p^* = {1, ..., p−1} of a prime p, with the
/// factorization of its order p − 1, which generator tests, element orders and
/// Pohlig–Hellman need.
///
/// Invariants: p is prime (BPSW, see primality.hpp), factorization() is the
/// verified factorization of p − 1. Elements are integers in [1, p−1]; functions
/// taking an element throw std::domain_error naming it when it is outside.

#include <optional>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/factorization.hpp"

namespace pqrl::dlp {

/// Z_p^* for a prime p.
class Group {
 public:
  /// Validates that p is prime (else std::domain_error naming p) and factors
  /// p − 1 with factor() (std::domain_error from there when it cannot).
  explicit Group(BigInt p);
  /// As above with the factorization of p − 1 given; throws std::domain_error
  /// when p is not prime or the factorization is not that of p − 1.
  Group(BigInt p, Factorization p_minus_1);

  /// The prime modulus.
  const BigInt& p() const { return p_; }
  /// The group order p − 1.
  BigInt order() const { return p_ - 1; }
  /// The factorization of p − 1, sorted by prime.
  const Factorization& factorization() const { return factorization_; }
  /// p as a word when p < 2^64 (the fast path), else nullopt.
  std::optional<std::uint64_t> p_u64() const { return p_u64_; }

  /// True iff g generates Z_p^*: g^((p−1)/q) ≠ 1 for every prime q | p − 1.
  /// Throws std::domain_error when g ∉ [1, p−1].
  bool is_generator(const BigInt& g) const;
  /// The least generator of Z_p^*.
  BigInt smallest_generator() const;
  /// A generator drawn uniformly among all φ(p−1) generators, by rejection from
  /// uniform elements of [1, p−1] drawn from `rng`.
  BigInt random_generator(Rng& rng) const;
  /// The multiplicative order of x (a divisor of p − 1). Throws std::domain_error
  /// when x ∉ [1, p−1].
  BigInt element_order(const BigInt& x) const;
  /// The factorization of element_order(x) (a sub-factorization of p − 1).
  Factorization element_order_factorization(const BigInt& x) const;
  /// base^exponent mod p, result in [0, p−1]. `base` is any integer (reduced mod p);
  /// a negative exponent inverts base first (std::domain_error if base ≡ 0 mod p).
  BigInt pow(const BigInt& base, const BigInt& exponent) const;
  /// a·b mod p for a, b in [0, p−1] (unchecked, for inner loops).
  BigInt mul(const BigInt& a, const BigInt& b) const;
  /// Throws std::domain_error "`who`: `what` = x outside [1, p−1] (p = ...)" when x ∉ [1, p−1].
  void check_element(const BigInt& x, const char* who, const char* what) const;

 private:
  BigInt p_;
  Factorization factorization_;
  std::optional<std::uint64_t> p_u64_;
};

}  // namespace pqrl::dlp
