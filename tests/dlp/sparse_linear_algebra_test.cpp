// The linear algebra of index calculus against planted solutions, in each of its
// arithmetics (one word for q < 2^64, two for q < 2^127, three for q < 2^191, NTL
// integers above) and on both of its final solvers (dense elimination, Wiedemann).
#include "pqrl/dlp/sparse_linear_algebra.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/primes.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::detail::LinearAlgebraStats;
using pqrl::dlp::detail::SparseRow;

// A homogeneous system whose solution with x_0 = 1 is a planted small integer
// vector a (a_0 = 1): each row has random small coefficients on `weight` − 1
// random columns and closes the sum to zero over the integers on a column with
// a = ±1. Rows span the complement of a with overwhelming probability, so the
// solution mod q is unique: x_c ≡ a_c for every column the solver determines.
struct Planted {
  std::vector<std::int64_t> a;
  std::vector<SparseRow> rows;
};

Planted planted_system(std::uint32_t columns, std::uint32_t rows, std::uint32_t weight,
                       std::uint64_t seed) {
  pqrl::Rng rng(seed);
  Planted s;
  s.a.resize(columns);
  std::vector<std::uint32_t> units;
  for (std::uint32_t c = 0; c < columns; ++c) {
    if (c == 0 || pqrl::uniform_below(rng, 6) == 0) {
      s.a[c] = c == 0 || pqrl::uniform_below(rng, 2) == 0 ? 1 : -1;
      units.push_back(c);
    } else {
      s.a[c] = static_cast<std::int64_t>(pqrl::uniform_below(rng, 200)) - 100;
    }
  }
  while (s.rows.size() < rows) {
    std::vector<std::int64_t> coef(columns, 0);
    for (std::uint32_t k = 0; k + 1 < weight; ++k) {
      coef[pqrl::uniform_below(rng, columns)] +=
          static_cast<std::int64_t>(pqrl::uniform_below(rng, 7)) - 3;
    }
    std::int64_t sum = 0;
    for (std::uint32_t c = 0; c < columns; ++c) sum += coef[c] * s.a[c];
    const std::uint32_t u = units[pqrl::uniform_below(rng, units.size())];
    // coef[u]·a_u must become coef[u]·a_u − sum: add −sum·a_u (a_u = ±1).
    coef[u] -= sum * s.a[u];
    SparseRow row;
    for (std::uint32_t c = 0; c < columns; ++c) {
      if (coef[c] != 0) row.emplace_back(c, static_cast<std::int32_t>(coef[c]));
    }
    if (row.size() >= 2) s.rows.push_back(std::move(row));
  }
  return s;
}

void expect_planted_solution(long q_bits, std::uint32_t columns, std::uint32_t rows,
                             std::uint32_t weight, bool expect_wiedemann) {
  pqrl::Rng rng(static_cast<std::uint64_t>(q_bits));
  const BigInt q = pqrl::dlp::random_prime(q_bits, rng);
  const Planted s = planted_system(columns, rows, weight, static_cast<std::uint64_t>(q_bits) + 7);
  LinearAlgebraStats stats;
  const auto x = pqrl::dlp::detail::solve_relations_mod(s.rows, columns, 0, q, 3, 2, stats);
  ASSERT_EQ(x.size(), columns);
  EXPECT_EQ(stats.wiedemann, expect_wiedemann) << "q of " << q_bits << " bits";
  std::uint32_t determined = 0;
  for (std::uint32_t c = 0; c < columns; ++c) {
    if (!x[c]) continue;
    ++determined;
    BigInt expected(s.a[c]);
    expected %= q;  // NTL's % is non-negative for q > 0
    ASSERT_EQ(*x[c], expected) << "column " << c << ", q of " << q_bits << " bits";
  }
  EXPECT_GE(determined, columns * 9 / 10) << "q of " << q_bits << " bits";
}

TEST(SparseLinearAlgebra, DenseEliminationFindsThePlantedSolutionInEveryArithmetic) {
  for (const long bits : {40L, 100L, 160L, 220L}) expect_planted_solution(bits, 300, 360, 8, false);
}

TEST(SparseLinearAlgebra, WiedemannFindsThePlantedSolutionInEveryArithmetic) {
  // (NTL integers above 2^191 are slow here and covered by the dense test.)
  for (const long bits : {40L, 100L, 160L}) {
    expect_planted_solution(bits, 1100, 1160, 45, true);
  }
}

}  // namespace
