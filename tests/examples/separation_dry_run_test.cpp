// `pqrl separation --dry-run`: lists the cells still to compute with costs estimated from
// a measured run (--cost-from), computes and writes nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "tests/examples/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using pqrl::testing::run_pqrl;
using pqrl::testing::slurp;
using ::testing::HasSubstr;

TEST(SeparationDryRun, ListsTheCellsWithEstimatesFromTheMeasuredRun) {
  const fs::path root =
      fs::temp_directory_path() / ("pqrl_dry_run_test_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string grid = " --envs sl --agents random,tabular --quiet";
  const auto calib =
      run_pqrl("separation --bits 8 --seeds 1" + grid + " --out " + (root / "calib").string());
  ASSERT_EQ(calib.exit_code, 0) << calib.err;
  const auto dry = run_pqrl("separation --bits 8,10 --seeds 2 --dry-run" + grid + " --out " +
                            (root / "new").string() + " --cost-from " + (root / "calib").string());
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  // 2 bits × 2 agents × 2 seeds = 8 cells; bits 8 measured, bits 10 from one size.
  EXPECT_THAT(dry.out, HasSubstr("b0008-sl-random-s01  ~"));
  EXPECT_THAT(dry.out, HasSubstr("b0010-sl-tabular-s00  ~"));
  EXPECT_THAT(dry.out, HasSubstr("(measured)"));
  EXPECT_THAT(dry.out, HasSubstr("(fitted)"));
  EXPECT_THAT(dry.out, HasSubstr("8 cells to compute (0 done"));
  EXPECT_THAT(dry.out, HasSubstr("from 2 measured cells"));
  EXPECT_FALSE(fs::exists(root / "new"));
  // Against the folder itself: its cells are done.
  const auto resumed = run_pqrl("separation --bits 8 --seeds 1 --dry-run" + grid + " --out " +
                                (root / "calib").string());
  EXPECT_THAT(resumed.out, HasSubstr("0 cells to compute (2 done"));
  fs::remove_all(root);
}

}  // namespace
