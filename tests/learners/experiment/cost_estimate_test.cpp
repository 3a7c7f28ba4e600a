// Cost estimates of separation cells from measured ones: the mean of the same kind where
// measured, a power law in the bits otherwise (exact on costs that follow one), nothing
// for an environment × agent never measured.
#include "pqrl/learners/experiment/cost_estimate.hpp"

#include <gtest/gtest.h>

namespace {

using pqrl::learners::agents::EnvKind;
using pqrl::learners::experiment::CellKey;
using pqrl::learners::experiment::CellResult;
using pqrl::learners::experiment::estimate_costs;

CellResult measured(long bits, EnvKind env, const std::string& agent, double seconds) {
  CellResult cell;
  cell.key = {bits, env, agent, 0};
  cell.timing.total_seconds = seconds;
  return cell;
}

TEST(EstimateCosts, MeasuredMeansPowerLawsAndUnknowns) {
  // The quantum agent on SL costs 0.01·bits²: 0.64 s at 8 bits, 2.56 s at 16 (two seeds
  // at 8 bits, 0.6 and 0.68 s, mean 0.64).
  const std::vector<CellResult> cells = {
      measured(8, EnvKind::sl, "quantum", 0.6), measured(8, EnvKind::sl, "quantum", 0.68),
      measured(16, EnvKind::sl, "quantum", 2.56), measured(8, EnvKind::cliffwalk, "random", 0.5)};
  const std::vector<CellKey> keys = {{8, EnvKind::sl, "quantum", 1},
                                     {64, EnvKind::sl, "quantum", 0},
                                     {32, EnvKind::cliffwalk, "random", 0},
                                     {8, EnvKind::deterministic, "quantum", 0}};
  const auto e = estimate_costs(keys, cells);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].basis, "measured");
  EXPECT_NEAR(*e[0].seconds, 0.64, 1e-12);
  EXPECT_EQ(e[1].basis, "fitted");
  EXPECT_NEAR(*e[1].seconds, 0.01 * 64 * 64, 1e-9);  // the power law 0.01·bits²
  EXPECT_EQ(e[2].basis, "fitted");                   // one measured size: its cost
  EXPECT_NEAR(*e[2].seconds, 0.5, 1e-12);
  EXPECT_EQ(e[3].basis, "unknown");
  EXPECT_FALSE(e[3].seconds.has_value());
}

}  // namespace
