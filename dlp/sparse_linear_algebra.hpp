#pragma once
/// \file
/// Sparse linear algebra modulo a prime q for index calculus: structured Gaussian
/// elimination (singleton removal, trimming the excess, merging light columns
/// through ±1 pivots, so coefficients stay small integers), then the remaining
/// system by dense Gaussian elimination when it is small, or by Wiedemann's
/// algorithm on AᵀA (NTL's MinPolySeq for Berlekamp–Massey) when it is not, then
/// back-substitution of the merged columns. Internal (namespace detail): callers
/// verify every value they use, so a column this code cannot determine is left
/// empty rather than guessed.

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::dlp::detail {

/// One sparse row Σ coefficient·x_column ≡ 0 (mod q): (column, coefficient) pairs,
/// columns strictly ascending, no zero coefficient.
using SparseRow = std::vector<std::pair<std::uint32_t, std::int32_t>>;

/// Counts of the linear algebra, for cost accounting and the README.
struct LinearAlgebraStats {
  /// Rows and columns after singleton removal (before merging).
  std::uint64_t rows_after_pruning = 0;
  std::uint64_t columns_after_pruning = 0;
  /// Columns and nonzeros of the system left after merging.
  std::uint64_t reduced_columns = 0;
  std::uint64_t reduced_nonzeros = 0;
  /// True when the reduced system went to Wiedemann, false for dense elimination.
  bool wiedemann = false;
  /// Field operations done (a multiply-add mod q, or a small-coefficient
  /// multiply-add in a sparse product, each counted as one).
  std::uint64_t field_operations = 0;
};

/// Rows and columns left after repeatedly deleting every row that holds a column
/// of weight one (those columns can never be solved for). Cheap: used by the
/// sieve to decide when it has enough relations.
std::pair<std::uint64_t, std::uint64_t> rows_and_columns_after_pruning(
    const std::vector<SparseRow>& rows, std::uint32_t columns);

/// Solves every row ≡ 0 (mod q) with x_reference = 1 and returns x for each column
/// it determines (nullopt elsewhere). q prime ≥ 3. `seed` drives Wiedemann's random
/// projections only; `threads` (≥ 1) share the products and eliminations, the
/// result does not depend on it. `progress` (may be empty) is called from the
/// calling thread with the fraction done of the final solve. Throws std::runtime_error when the
/// reduced system has no solution with x_reference = 1 (too few relations).
std::vector<std::optional<BigInt>> solve_relations_mod(
    const std::vector<SparseRow>& rows, std::uint32_t columns, std::uint32_t reference,
    const BigInt& q, std::uint64_t seed, int threads, LinearAlgebraStats& stats,
    const std::function<void(double)>& progress = {});

}  // namespace pqrl::dlp::detail
