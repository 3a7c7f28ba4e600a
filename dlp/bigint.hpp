#pragma once
/// \file
/// The one big-integer type of the public API (NTL::ZZ, backed by GMP) and the
/// conversions every module needs: decimal text in and out, and uniform draws from
/// our own generator (never NTL's global one, so results are reproducible).

#include <NTL/ZZ.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "pqrl/core/random.hpp"

namespace pqrl::dlp {

/// Arbitrary-precision integer used throughout pqrl's public API.
using BigInt = NTL::ZZ;

/// Most digits parse_bigint accepts (about 332,000 bits, far beyond any prime we use).
inline constexpr std::size_t max_decimal_digits = 100000;

/// Parses a decimal integer (optional leading '-', at most max_decimal_digits digits,
/// nothing else). Throws std::invalid_argument naming `what` and the text (its first
/// 40 characters) when it is not one.
BigInt parse_bigint(std::string_view text, std::string_view what = "integer");

/// Decimal text of `value`.
std::string to_string(const BigInt& value);

/// `value` as uint64; throws std::out_of_range when it is negative or ≥ 2^64.
std::uint64_t to_u64(const BigInt& value);

/// BigInt from a uint64 (NTL's conv takes signed long only).
BigInt from_u64(std::uint64_t value);

/// Uniform integer in [0, n), drawn from `rng` by rejection on ceil(log2 n) bits.
/// Throws std::invalid_argument when n ≤ 0.
BigInt random_below(Rng& rng, const BigInt& n);

/// Uniform integer with exactly `bits` bits (top bit set); bits ≥ 1, else std::invalid_argument.
BigInt random_bits_exact(Rng& rng, long bits);

}  // namespace pqrl::dlp
