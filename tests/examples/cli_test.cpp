#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/examples/cli_runner.hpp"

namespace {

using pqrl::testing::run_pqrl;
using ::testing::HasSubstr;

TEST(Cli, HelpAndVersionExitZero) {
  const auto help = run_pqrl("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("isprime"));
  const auto version = run_pqrl("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.out, HasSubstr("pqrl "));
}

TEST(Cli, UnknownSubcommandIsExitTwoWithOneLine) {
  const auto r = run_pqrl("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(r.err, HasSubstr("frobnicate"));
}

TEST(Cli, MissingSubcommandIsExitTwo) { EXPECT_EQ(run_pqrl("").exit_code, 2); }

}  // namespace
