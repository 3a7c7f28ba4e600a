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
///
/// Work is counted in one unit for every method, the group operation (one
/// multiplication mod p; a k-bit exponentiation counts 2k); index calculus converts
/// its sieve, linear algebra and descents at the measured rates of dlp/README.md.

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"

namespace pqrl::dlp {

class IndexCalculusTable;

/// Which algorithm dlog() runs.
enum class DlogMethod {
  /// Pohlig–Hellman, each prime part by the fastest of BSGS, rho and index
  /// calculus (the crossover rule of dlp/README.md: index calculus, covering every
  /// exponent-1 part of 24 bits or more, when 2^16 < p < 2^200 and rho's expected
  /// time on some part exceeds index calculus's measured time for p; on safe primes
  /// that is from about 46 bits).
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
  /// Pohlig–Hellman with every prime part q of at least 10 bits and exponent 1 by
  /// index calculus (index_calculus.hpp), the rest as pohlig_hellman. Needs
  /// 2^16 < p < 2^200, else std::domain_error.
  index_calculus,
};

/// "auto", "bsgs", "rho", "pohlig-hellman" or "index-calculus".
std::string_view to_string(DlogMethod method);
/// Inverse of to_string; throws std::invalid_argument naming the text otherwise.
DlogMethod parse_dlog_method(std::string_view text);

/// Everything a discrete-log call can be told.
struct DlogOptions {
  /// The algorithm (automatic: the crossover rule).
  DlogMethod method = DlogMethod::automatic;
  /// Seed of every random choice (rho's walks, index calculus's projections and
  /// descents); the answer does not depend on it, only the work does.
  std::uint64_t seed = 0;
  /// Work allowed, in group operations; nullopt = unlimited.
  std::optional<std::uint64_t> budget;
  /// Worker threads for index calculus (sieve and linear algebra, ≥ 1); results and
  /// work do not depend on it.
  int threads = 1;
  /// A precomputation for (p, g) to reuse (not owned; may be null). With auto,
  /// pohlig-hellman or index-calculus its parts are solved by a descent only (bsgs
  /// and rho ignore it); a table for another p or g is std::invalid_argument.
  const IndexCalculusTable* table = nullptr;
  /// Progress of long phases (phase name, fraction done); may be empty.
  std::function<void(std::string_view phase, double fraction)> progress;
};

/// The outcome of solve_dlog.
struct DlogResult {
  /// The log, or nullopt when the budget ran out first.
  std::optional<BigInt> y;
  /// The method that did the work: "bsgs", "rho", "pohlig-hellman" (BSGS and rho
  /// parts only) or "index-calculus" (at least one part by index calculus).
  DlogMethod method_used = DlogMethod::pohlig_hellman;
  /// Work done, in group operations (also when the budget ran out).
  std::uint64_t work = 0;
  /// Wall time in seconds (informative; never part of a decision).
  double seconds = 0;
};

/// The expected work of solve_dlog(group, g, x, options), in group operations, before
/// anything runs: per prime part q^e of ord(g), e·2√q for BSGS and e·1.5√q for rho
/// (the measured median), and for index calculus its measured time for bits(p)
/// converted at the time of a group operation (1.8 ns below 2^64, 60 ns above), as
/// the crossover rule of `automatic` does. A double, since a 1024-bit safe prime needs
/// about 2^512. Only an estimate (rho's work is random): callers compare it with a
/// budget to refuse what cannot finish, never to decide an answer. Throws
/// std::domain_error for g outside [1, p−1].
double expected_dlog_work(const Group& group, const BigInt& g, const DlogOptions& options = {});

/// The discrete log with every option: as dlog(), but a spent budget returns
/// y = nullopt (never an exception), and the work and the method are reported.
/// Deterministic in (inputs, options other than threads and progress).
DlogResult solve_dlog(const Group& group, const BigInt& g, const BigInt& x,
                      const DlogOptions& options = {});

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

/// dlog() for a classical agent with a budget of work: `automatic` (so index
/// calculus where it is the fastest), returning nullopt as soon as more than
/// max_group_operations group operations would be spent. A group operation is one
/// modular multiplication; an exponentiation with a k-bit exponent counts 2k; index
/// calculus converts at the rates of dlp/README.md. Checking the inputs (the order
/// of g, membership of x) is not counted. Deterministic in (inputs, budget, seed):
/// never wall-clock. Same exceptions as dlog().
std::optional<BigInt> dlog_with_budget(const Group& group, const BigInt& g, const BigInt& x,
                                       std::uint64_t max_group_operations, std::uint64_t seed = 0);

}  // namespace pqrl::dlp
