#pragma once
/// \file
/// The 64-bit fast path: Montgomery arithmetic modulo an odd n < 2^64 with
/// 64×64→128-bit products. The discrete-log walks spend all their time in
/// `mul`, so it works on plain words and never touches the heap.

#include <cstdint>

#include "pqrl/core/int128.hpp"

namespace pqrl::dlp::detail {

/// (a * b) mod n for any n ≥ 1, through one 128-bit product.
inline std::uint64_t mul_mod_u64(std::uint64_t a, std::uint64_t b, std::uint64_t n) noexcept {
  return static_cast<std::uint64_t>(static_cast<uint128>(a) * b % n);
}

/// base^exponent mod n for any n ≥ 1 (square-and-multiply on 128-bit products).
inline std::uint64_t pow_mod_u64(std::uint64_t base, std::uint64_t exponent,
                                 std::uint64_t n) noexcept {
  std::uint64_t result = 1 % n;
  base %= n;
  while (exponent != 0) {
    if (exponent & 1U) result = mul_mod_u64(result, base, n);
    base = mul_mod_u64(base, base, n);
    exponent >>= 1U;
  }
  return result;
}

/// Montgomery form modulo an odd n in [3, 2^64), R = 2^64. Elements are kept in
/// [0, n) in Montgomery representation (a·R mod n), which is one-to-one, so two
/// elements are equal exactly when their representations are: the rho walks may
/// hash and compare representations directly.
class Montgomery {
 public:
  /// Precondition (unchecked, kernel layer): n odd and n ≥ 3.
  explicit Montgomery(std::uint64_t n) noexcept : n_(n) {
    // Newton iteration for n^{-1} mod 2^64: each step doubles the correct bits.
    std::uint64_t inv = n;  // correct to 3 bits for odd n
    for (int i = 0; i < 5; ++i) inv *= 2 - n * inv;
    n_inv_ = inv;
    r2_ = static_cast<std::uint64_t>((static_cast<uint128>(1) << 64) % n);  // R mod n
    r2_ = mul_mod_u64(r2_, r2_, n);                                         // R^2 mod n
    one_ = to_mont(1);
  }

  /// The odd modulus n.
  std::uint64_t modulus() const noexcept { return n_; }
  /// 1 in Montgomery form.
  std::uint64_t one() const noexcept { return one_; }

  /// a·b·R^{-1} mod n for a, b in [0, n). The high-word subtraction variant
  /// never overflows, so it is valid for every odd n < 2^64 (also n ≥ 2^63).
  std::uint64_t mul(std::uint64_t a, std::uint64_t b) const noexcept {
    const uint128 t = static_cast<uint128>(a) * b;
    const std::uint64_t m = static_cast<std::uint64_t>(t) * n_inv_;
    const std::uint64_t mn_high = static_cast<std::uint64_t>((static_cast<uint128>(m) * n_) >> 64);
    const std::uint64_t t_high = static_cast<std::uint64_t>(t >> 64);
    const std::uint64_t diff = t_high - mn_high;
    return t_high < mn_high ? diff + n_ : diff;
  }

  /// Montgomery form of a (any 64-bit a).
  std::uint64_t to_mont(std::uint64_t a) const noexcept { return mul(a % n_, r2_); }
  /// Ordinary residue of a Montgomery-form value.
  std::uint64_t from_mont(std::uint64_t a) const noexcept { return mul(a, 1); }

  /// base^exponent with base in Montgomery form; result in Montgomery form.
  std::uint64_t pow(std::uint64_t base, std::uint64_t exponent) const noexcept {
    std::uint64_t result = one_;
    while (exponent != 0) {
      if (exponent & 1U) result = mul(result, base);
      base = mul(base, base);
      exponent >>= 1U;
    }
    return result;
  }

 private:
  std::uint64_t n_;
  std::uint64_t n_inv_ = 0;
  std::uint64_t r2_ = 0;
  std::uint64_t one_ = 0;
};

}  // namespace pqrl::dlp::detail
