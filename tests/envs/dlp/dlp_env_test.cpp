#include "pqrl/envs/dlp/dlp_env.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace {

TEST(DlpEnvActions, LabelsAndActionsAreInverse) {
  EXPECT_EQ(pqrl::envs::label_of_action(pqrl::envs::action_of_label(+1)), +1);
  EXPECT_EQ(pqrl::envs::label_of_action(pqrl::envs::action_of_label(-1)), -1);
  EXPECT_EQ(pqrl::envs::action_of_label(+1), 0);
  EXPECT_EQ(pqrl::envs::action_of_label(-1), 1);
}

TEST(DlpEnvActions, BadValuesNameThemselves) {
  try {
    pqrl::envs::label_of_action(2);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("action 2"));
  }
  EXPECT_THROW(pqrl::envs::action_of_label(0), std::invalid_argument);
}

}  // namespace
