#pragma once
/// \file
/// Relation collection for index calculus in Z_p^*: the linear sieve of
/// Coppersmith, Odlyzko and Schroeppel. With H = ⌈√p⌉ and J = H² − p,
///   (H + c1)(H + c2) ≡ J + (c1 + c2)·H + c1·c2   (mod p),
/// and the right side is an integer of about √p·(c1 + c2) bits, so it is far
/// likelier to be smooth than a random residue. For a fixed c1 it is linear in c2,
/// so each line c1 is sieved over c2 ∈ [c1, C) with one root per factor-base prime.
/// A relation says log(H + c1) + log(H + c2) = Σ e·log ℓ; the H + c are unknowns
/// beside the factor-base primes, and one prime above the factor base (the single
/// large prime) is allowed.
///
/// Work is split into chunks of consecutive lines (chunk k = lines
/// [k·lines_per_chunk, (k+1)·lines_per_chunk)); a chunk's relations depend only on
/// (p, parameters, k), so the set of relations is the same for any thread count.
/// Internal to index calculus (namespace detail); requires p < 2^200 so that every
/// sieve value fits in 128 bits.

#include <cstdint>
#include <utility>
#include <vector>

#include "pqrl/core/int128.hpp"
#include "pqrl/dlp/bigint.hpp"

namespace pqrl::dlp::detail {

/// Sizes of the linear sieve.
struct SieveParams {
  /// Factor-base bound B: the primes below it.
  std::uint32_t smoothness_bound = 0;
  /// Sieve width C: c1 ≤ c2 < C.
  std::uint32_t width = 0;
  /// Largest single large prime accepted in a relation (≤ B², else B²).
  std::uint64_t large_prime_bound = 0;
  /// Lines per chunk (the unit of parallel work and of determinism).
  std::uint32_t lines_per_chunk = 16;
};

/// (H + c1)(H + c2) ≡ ∏ prime^exponent (mod p): primes below B or one large prime.
struct SieveRelation {
  std::uint32_t c1 = 0;
  std::uint32_t c2 = 0;
  /// (prime, exponent) pairs, primes ascending.
  std::vector<std::pair<std::uint64_t, std::int32_t>> factors;
};

/// Work counted while sieving one chunk (converted to group operations by the caller).
struct SieveWork {
  /// Sieve cells initialised and scanned (Σ line lengths).
  std::uint64_t cells = 0;
  /// Root computations (one per prime per line).
  std::uint64_t roots = 0;
  /// Candidates trial-divided.
  std::uint64_t survivors = 0;
  SieveWork& operator+=(const SieveWork& o) {
    cells += o.cells;
    roots += o.roots;
    survivors += o.survivors;
    return *this;
  }
};

/// The precomputed state of one linear sieve over p: H, J, the factor base and
/// per-prime residues. Immutable after construction, so chunks run in parallel.
class LinearSieve {
 public:
  /// Precondition: p prime, 2^20 < p < 2^200, params sane (checked by the caller).
  LinearSieve(const BigInt& p, const SieveParams& params);

  /// The factor-base primes (ascending, all primes below B).
  const std::vector<std::uint32_t>& factor_base() const { return primes_; }
  /// H = ⌈√p⌉.
  const BigInt& h() const { return h_big_; }
  /// Number of chunks that cover the whole triangle c1 ≤ c2 < C.
  std::uint32_t chunk_count() const;
  /// The parameters in use.
  const SieveParams& params() const { return params_; }

  /// Relations of chunk `chunk` in (c1, c2) order, and the work done.
  std::vector<SieveRelation> sieve_chunk(std::uint32_t chunk, SieveWork& work) const;

 private:
  SieveParams params_;
  BigInt h_big_;
  uint128 h_ = 0;
  uint128 j_ = 0;
  std::vector<std::uint32_t> primes_;
  std::vector<std::uint8_t> logs_;
  std::vector<std::uint32_t> h_mod_;  // H mod ℓ
  std::vector<std::uint32_t> p_mod_;  // p mod ℓ
  std::size_t first_sieved_ = 0;      // primes before this index are not sieved (too small)
  int small_prime_allowance_ = 0;     // expected log2 contribution of the unsieved primes
};

}  // namespace pqrl::dlp::detail
