#pragma once
/// \file
/// Discrete logarithms in Z_p^*: baby-step giant-step, Pollard rho with
/// distinguished points, and Pohlig–Hellman over the factorization of the order
/// of g (prime powers included), which solves each prime-order part with one of
/// the former. Moduli below 2^64 run on the 64-bit Montgomery fast path (no heap
/// integers per step); larger moduli on NTL integers.
///
/// Conventions. g need not generate Z_p^*: the log is taken in the cyclic subgroup
/// <g> of order n = ord(g), and the answer y is the unique y ∈ [0, n−1] ⊆ [0, p−2]
/// with g^y = x (for a generator, n = p − 1). Every answer is verified (g^y == x)
/// before it is returned. Bad input throws std::domain_error naming the value:
/// g or x outside [1, p−1], or x not a power of g.
/// Randomness: rho draws its walks from Rng(seed); the answer does not depend on the
/// seed (it is unique), only the work does.

#include <cstdint>
#include <optional>
#include <string_view>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"

namespace pqrl::dlp {

/// Which algorithm dlog() runs.
enum class DlogMethod {
  /// Pohlig–Hellman (the fastest of the three for every order).
  automatic,
  /// Baby-step giant-step on the whole of <g>: ⌈√n⌉ table entries, so n ≤ 2^44
  /// (about 100 MB), else std::domain_error.
  bsgs,
  /// Pollard rho (r-adding walk, distinguished points) on the whole of <g>;
  /// about 1.3·√n multiplications; composite n is handled through the gcd.
  rho,
  /// Pohlig–Hellman; each prime-order part by BSGS when its prime is below 2^36,
  /// else by rho.
  pohlig_hellman,
};

/// "auto", "bsgs", "rho" or "pohlig-hellman".
std::string_view to_string(DlogMethod method);
/// Inverse of to_string; throws std::invalid_argument naming the text otherwise.
DlogMethod parse_dlog_method(std::string_view text);

/// y ∈ [0, ord(g) − 1] with g^y = x mod p (see the file comment). Throws
/// std::domain_error for g or x outside [1, p−1], x ∉ <g>, or a BSGS table too large.
BigInt dlog(const Group& group, const BigInt& g, const BigInt& x,
            DlogMethod method = DlogMethod::automatic, std::uint64_t seed = 0);

/// Pohlig–Hellman with every prime-order part solved by `part_method` (bsgs or
/// rho; automatic picks as pohlig_hellman does), so the two part solvers can be
/// checked against each other on large smooth orders. Throws
/// std::invalid_argument for part_method = pohlig_hellman; else as dlog().
BigInt dlog_pohlig_hellman(const Group& group, const BigInt& g, const BigInt& x,
                           DlogMethod part_method, std::uint64_t seed = 0);

/// dlog() for a classical agent with a budget of work: Pohlig–Hellman as in
/// `automatic`, returning nullopt as soon as more than max_group_operations group
/// operations would be spent. A group operation is one modular multiplication; an
/// exponentiation with a k-bit exponent counts 2k. Checking the inputs (the order of
/// g, membership of x) is not counted. Deterministic in (inputs, budget, seed):
/// never wall-clock. Same exceptions as dlog().
std::optional<BigInt> dlog_with_budget(const Group& group, const BigInt& g, const BigInt& x,
                                       std::uint64_t max_group_operations, std::uint64_t seed = 0);

}  // namespace pqrl::dlp
