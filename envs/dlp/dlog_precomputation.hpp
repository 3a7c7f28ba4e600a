#pragma once
/// \file
/// The environment's own discrete-log precomputation. Cliffwalk-DLP labels a
/// deterministic move to i + 1 by f_s(i + 1), hence by log_g(i + 1): on a safe prime
/// that needs index calculus, whose table (dlp::IndexCalculusTable) is built once per
/// instance (p, g) and kept on disk like any expensive artefact. Its cost is the
/// environment's: it is recorded here and reported with the environment, never
/// charged to an agent, and no agent ever sees the table (the oracle boundary of
/// dlp_env.hpp is unchanged: the environment's logs go into its protected record).
///
/// Cache. One file per (p, g) under a folder the caller names (the experiment uses
/// its run folder's `cache/` or $PQRL_CACHE): `index-calculus-v1-<bits>-<hash>.txt`,
/// the table's own versioned, checksummed text written atomically
/// (IndexCalculusTable::save). A file that does not load (torn, tampered, another
/// p or g) is built again and replaced. The table depends only on (p, g) and the
/// fixed build seed, so every process builds the same file.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/index_calculus.hpp"

namespace pqrl::envs {

/// What the environment's precomputation cost.
struct DlogPrecomputationCost {
  /// Work of the build in group operations (dlp's work unit), as recorded in the table:
  /// the same whether this process built it or loaded it from the cache.
  std::uint64_t work = 0;
  /// Wall time this process spent: the build, or the load of a cached table.
  double seconds = 0;
  /// True when the table came from the cache file.
  bool from_cache = false;
  /// Primes with known logs.
  std::uint64_t known_primes = 0;
  /// The cache file (empty when kept in memory only).
  std::filesystem::path file;
};

/// An environment's table with its cost.
struct DlogPrecomputation {
  /// The table (shared by the copies of an environment and by the cells of one instance).
  std::shared_ptr<const dlp::IndexCalculusTable> table;
  /// What it cost.
  DlogPrecomputationCost cost;
};

/// True when labelling states of (group, g) by their logs needs an index-calculus
/// table: 2^16 < p < 2^200 and ord(g) has a prime part with exponent 1 of at least
/// 24 bits (a safe prime from about 26 bits; never a 2^16-smooth p − 1, which
/// Pohlig–Hellman solves in microseconds).
bool needs_dlog_precomputation(const dlp::Group& group, const dlp::BigInt& g);

/// The cache file name for (p, g): "index-calculus-v1-<bits(p)>-<16 hex digits of
/// FNV-1a of "p:g">.txt".
std::string dlog_precomputation_file_name(const dlp::Group& group, const dlp::BigInt& g);

/// The table for (group, g), loaded from `cache_dir` when a valid file is there, else
/// built (seed 0, the default sieve sizes, `threads` workers; the result does not
/// depend on them) and saved there atomically; `cache_dir` empty: built in memory
/// only. `progress` (may be empty) sees the build's phases. Throws std::domain_error
/// when needs_dlog_precomputation is false, std::runtime_error naming the file when
/// it cannot be written.
DlogPrecomputation cached_dlog_precomputation(const dlp::Group& group, const dlp::BigInt& g,
                                              const std::filesystem::path& cache_dir,
                                              int threads = 1,
                                              const dlp::ProgressCallback& progress = {});

}  // namespace pqrl::envs
