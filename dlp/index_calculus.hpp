#pragma once
/// \file
/// Index calculus for discrete logs in Z_p^*, for the prime-order parts of ord(g)
/// that are too large for rho (in practice the q of a safe prime p = 2q + 1; the
/// other parts go through Pohlig–Hellman in dlog()).
///
/// An IndexCalculusTable is the reusable precomputation for a pair (p, g): the
/// logs, to base g and modulo each covered prime q, of every factor-base prime and
/// of the large primes the sieve met. Building it runs
///   1. the linear sieve (sieve.hpp) over chunks of lines, in parallel, merged in
///      chunk order so the relations do not depend on the thread count;
///   2. structured Gaussian elimination and dense elimination or Wiedemann mod q
///      (sparse_linear_algebra.hpp);
///   3. a check of every solved log by exponentiation (ℓ^((p−1)/q) against the
///      reference prime's power), keeping only the logs that pass;
///   4. the log of g itself by a descent, to normalise.
/// Each further log is one descent: x·g^r ≡ a/b (mod p), r random from the seed,
/// with a and b splitting over primes with known logs. From 2^40 on, the pairs
/// (a, b) are the small combinations of a Gauss-reduced basis of the lattice
/// a ≡ b·x·g^r (mod p), both sides sieved at once (a lattice sieve); below, a
/// walk over r with a, b ≈ √p from a half extended Euclid. Every answer of dlog()
/// built on it is checked (g^y == x).
///
/// Sizes: p from 2^16 up to 2^200 (every sieve value fits 128 bits); beyond that
/// index calculus is refused with std::domain_error (it would take years anyway).
/// Work is counted in group operations (dlp/work.hpp) at the rates in dlp/README.md.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "pqrl/core/int128.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/work.hpp"

namespace pqrl::dlp {

/// Sizes of the linear sieve; a zero field is chosen from bits(p) by
/// default_index_calculus_params (the rule documented in dlp/README.md).
struct IndexCalculusParams {
  /// Factor-base bound B (the primes below it).
  std::uint32_t smoothness_bound = 0;
  /// Sieve width C: pairs 0 ≤ c1 ≤ c2 < C.
  std::uint32_t sieve_width = 0;
  /// Largest single large prime kept in a relation (at most B²).
  std::uint64_t large_prime_bound = 0;
};

/// The measured rule for B, C and the large-prime bound as a function of bits(p).
IndexCalculusParams default_index_calculus_params(long p_bits);

/// Progress report: a phase name ("sieve", "linear algebra", "descent") and the
/// fraction of it done, in [0, 1].
using ProgressCallback = std::function<void(std::string_view phase, double fraction)>;

/// How to build a table.
struct IndexCalculusOptions {
  /// Sieve sizes (zero fields: the default rule).
  IndexCalculusParams params;
  /// Worker threads for the sieve (≥ 1); the result does not depend on it.
  int threads = 1;
  /// Seed of the random choices (Wiedemann's projections, the descents).
  std::uint64_t seed = 0;
  /// Prime parts q of ord(g) with exponent 1 and at least this many bits are
  /// covered (smaller ones are cheap for Pohlig–Hellman).
  long min_part_bits = 24;
  /// Called now and then from the calling thread; may be empty.
  ProgressCallback progress;
};

/// What building a table cost and produced.
struct IndexCalculusCost {
  /// Work in group operations (dlp/work.hpp).
  std::uint64_t work = 0;
  /// Factor-base primes, relations collected, sieve chunks used.
  std::uint64_t factor_base = 0;
  std::uint64_t relations = 0;
  std::uint64_t chunks = 0;
  /// Columns after singleton removal and after merging (the last covered part).
  std::uint64_t columns = 0;
  std::uint64_t reduced_columns = 0;
  /// Primes whose logs passed the check, over all primes met.
  std::uint64_t known_logs = 0;
  /// The work split by phase: the sieve; the linear algebra with the checks of the
  /// logs; the descent of g. For calibrating the rates (dlp/README.md); not stored
  /// in the file (zero for a loaded table).
  std::uint64_t sieve_work = 0;
  std::uint64_t linear_algebra_work = 0;
  std::uint64_t descent_work = 0;
  /// Wall time of the build in seconds (informative only; never used for decisions).
  double seconds = 0;
};

/// The reusable precomputation of index calculus for (p, g).
class IndexCalculusTable {
 public:
  /// Builds the table for base g of `group`. Throws std::domain_error for g outside
  /// [1, p−1], p outside [2^16, 2^200), or no prime part of ord(g) to cover;
  /// std::invalid_argument for bad options. `meter` (optional) is charged with the
  /// work and throws detail::BudgetExhausted when it runs out.
  static IndexCalculusTable build(const Group& group, const BigInt& g,
                                  const IndexCalculusOptions& options = {},
                                  detail::WorkMeter* meter = nullptr);

  /// The prime p.
  const BigInt& p() const { return p_; }
  /// The base g.
  const BigInt& g() const { return g_; }
  /// The covered prime parts q of ord(g), ascending.
  const std::vector<BigInt>& parts() const { return parts_; }
  /// The sieve sizes used.
  const IndexCalculusParams& params() const { return params_; }
  /// What the build cost (as recorded in the file for a loaded table).
  const IndexCalculusCost& cost() const { return cost_; }
  /// Number of primes with known logs.
  std::size_t known_primes() const { return primes_.size(); }

  /// log_g x mod q for every covered part q (same order as parts()), by one
  /// descent seeded with `seed`. x must be in [1, p−1] (std::domain_error
  /// otherwise). The values are unchecked here; dlog() checks the full answer.
  std::vector<BigInt> part_logs(const BigInt& x, std::uint64_t seed,
                                detail::WorkMeter* meter = nullptr) const;

  /// Writes the table to `path` atomically (a temporary file in the same folder,
  /// flushed, renamed over the target). Versioned text format with a checksum.
  /// Throws std::runtime_error naming the path when it cannot write.
  void save(const std::filesystem::path& path) const;

  /// Reads a table written by save() and checks it belongs to (group.p(), g):
  /// std::invalid_argument naming the file when it is unreadable, of another
  /// format version, corrupt (checksum, syntax, or a sampled log that fails its
  /// check), or made for another p or g (naming both values).
  static IndexCalculusTable load(const std::filesystem::path& path, const Group& group,
                                 const BigInt& g);

 private:
  IndexCalculusTable() = default;

  BigInt p_;
  BigInt g_;
  std::vector<BigInt> parts_;
  IndexCalculusParams params_;
  IndexCalculusCost cost_;
  // Primes with known logs (ascending) and their logs per part.
  std::vector<std::uint64_t> primes_;
  std::vector<std::vector<BigInt>> logs_;  // logs_[part][index of prime]
  std::unordered_map<std::uint64_t, std::uint32_t> index_of_;
  std::uint64_t max_prime_ = 0;
  // For the known odd primes up to the smoothness bound (same indices as primes_):
  // the inverse mod 2^64 and 2^128 and ⌊(2^k − 1)/ℓ⌋, so ℓ | v iff v·inverse ≤
  // that limit, and then v/ℓ = v·inverse (the descent's trial division).
  struct Divisor {
    std::uint64_t inv64 = 0;
    std::uint64_t limit64 = 0;
    uint128 inv128 = 0;
    uint128 limit128 = 0;
  };
  std::vector<Divisor> divisors_;

  void index_primes();
  friend struct IndexCalculusBuilder;
};

}  // namespace pqrl::dlp
