// MountainCar-v0 against values derived by hand from Gymnasium's equations
// (/work/shared/facts/classic_control.md).
#include "pqrl/envs/mountain_car.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pqrl/envs/registry.hpp"

namespace {

using pqrl::envs::MountainCar;
using pqrl::envs::MountainCarReward;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd vec(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

TEST(MountainCar, StepFollowsTheUpdateOrder) {
  // From (p, v) = (−0.5, 0.01) with action 2: v' = 0.01 + (0.001 + cos(−1.5)·(−0.0025)),
  // cos(1.5) = 0.0707372016677029…, so v' = 0.010823156995830743 and p' = p + v' (new v).
  MountainCar env;
  env.set_state(vec(-0.5, 0.01));
  const auto r = env.step(2);
  EXPECT_NEAR(env.state()[1], 0.010823156995830743, 1e-17);
  EXPECT_NEAR(env.state()[0], -0.5 + 0.010823156995830743, 1e-16);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
  // At p = −π/6 gravity vanishes (cos(−π/2) ≈ 6e-17): action 1 keeps v, action 0 subtracts 0.001.
  env.set_state(vec(-std::numbers::pi / 6, 0.0));
  env.step(1);
  EXPECT_NEAR(env.state()[1], 0.0, 1e-18);
  env.set_state(vec(-std::numbers::pi / 6, 0.0));
  env.step(0);
  EXPECT_NEAR(env.state()[1], -0.001, 1e-18);
}

TEST(MountainCar, VelocityIsClippedBeforeThePositionMoves) {
  // At p = −0.6, cos(−1.8) < 0 so gravity pushes right: v = 0.07 + 0.001 + 0.000568 > 0.07 → 0.07,
  // and the position moves by the clipped 0.07.
  MountainCar env;
  env.set_state(vec(-0.6, 0.07));
  env.step(2);
  EXPECT_EQ(env.state()[1], 0.07);
  EXPECT_EQ(env.state()[0], -0.6 + 0.07);
  env.set_state(vec(0.0, -0.07));
  env.step(0);  // v = −0.07 − 0.001 − 0.0025 → −0.07
  EXPECT_EQ(env.state()[1], -0.07);
  EXPECT_EQ(env.state()[0], 0.0 - 0.07);
}

TEST(MountainCar, LeftWallStopsTheCar) {
  // From (−1.19, −0.07), action 0: v ≈ −0.0687, p ≈ −1.2587 → clipped to −1.2, and v < 0 → 0.
  MountainCar env;
  env.set_state(vec(-1.19, -0.07));
  env.step(0);
  EXPECT_EQ(env.state()[0], -1.2);
  EXPECT_EQ(env.state()[1], 0.0);
  // The right end clips the position but keeps the velocity (and reaches the goal).
  env.set_state(vec(0.59, 0.07));
  const auto r = env.step(2);
  EXPECT_EQ(env.state()[0], 0.6);
  EXPECT_EQ(env.state()[1], 0.07);
  EXPECT_TRUE(r.terminated);
}

TEST(MountainCar, TerminatesAtTheGoalOnlyWithNonNegativeVelocity) {
  MountainCar env;
  env.set_state(vec(0.49, 0.02));  // v ≈ 0.01975 > 0, p ≈ 0.50975 ≥ 0.5
  auto r = env.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);  // −1 also on the terminating step
  EXPECT_THAT([&] { env.step(1); }, ThrowsMessage<std::logic_error>(HasSubstr("MountainCar-v0")));
  env.set_state(vec(0.6, 0.0));  // v = −0.001 − cos(1.8)·0.0025 ≈ −0.000432 < 0 at p ≈ 0.5996
  r = env.step(0);
  EXPECT_GE(env.state()[0], 0.5);
  EXPECT_LT(env.state()[1], 0.0);
  EXPECT_FALSE(r.terminated);
}

TEST(MountainCar, HeightRewardIsMinusOnePlusTheHillHeightAfterTheStep) {
  EXPECT_EQ(MountainCar::height(0.0), 0.55);
  EXPECT_NEAR(MountainCar::height(std::numbers::pi / 6), 1.0, 1e-15);
  EXPECT_NEAR(MountainCar::height(-std::numbers::pi / 6), 0.1, 1e-15);
  MountainCar standard(MountainCarReward::standard), height(MountainCarReward::height);
  standard.set_state(vec(-0.5, 0.01));
  height.set_state(vec(-0.5, 0.01));
  EXPECT_EQ(standard.step(2).reward, -1.0);
  const auto r = height.step(2);
  const double p = height.state()[0];
  EXPECT_EQ(p, standard.state()[0]);  // the variant changes only the reward
  EXPECT_NEAR(r.reward, -1.0 + 0.45 * std::sin(3 * p) + 0.55, 1e-15);
  // On the terminating step too.
  height.set_state(vec(0.49, 0.02));
  const auto last = height.step(1);
  EXPECT_TRUE(last.terminated);
  EXPECT_NEAR(last.reward, -1.0 + 0.45 * std::sin(3 * height.state()[0]) + 0.55, 1e-15);
}

TEST(MountainCar, BadActionsAreOutOfRange) {
  MountainCar env;
  env.reset(2);
  EXPECT_THAT([&] { env.step(3); }, ThrowsMessage<std::out_of_range>(
                                        HasSubstr("MountainCar-v0: action 3 outside [0, 3)")));
}

TEST(MountainCar, ResetIsSeededAndInRange) {
  MountainCar a, b;
  EXPECT_EQ(a.reset(4), b.reset(4));
  double low = 0, high = -1;
  for (int i = 0; i < 2000; ++i) {
    a.reset();
    const double p = a.state()[0];
    ASSERT_GE(p, -0.6);
    ASSERT_LT(p, -0.4);
    ASSERT_EQ(a.state()[1], 0.0);
    low = i == 0 ? p : std::min(low, p);
    high = i == 0 ? p : std::max(high, p);
  }
  EXPECT_LT(low, -0.599);
  EXPECT_GT(high, -0.401);
  const auto space = a.observation_space();
  EXPECT_EQ(space.low[0], -1.2f);
  EXPECT_EQ(space.high[1], 0.07f);
}

TEST(MountainCar, TimeLimitTruncatesAt200) {
  // Doing nothing never reaches the goal: the episode is truncated at step 200.
  auto env = pqrl::envs::make("MountainCar-v0");
  env->reset(0);
  int steps = 0;
  pqrl::envs::StepResult r;
  do {
    r = env->step(1);
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(MountainCar, SwingingReachesTheGoal) {
  // Accelerating along the velocity (the textbook energy-pumping policy) terminates
  // within the limit, with terminated and not truncated.
  auto env = pqrl::envs::make("MountainCar-v0");
  env->reset(0);
  pqrl::envs::StepResult r;
  int steps = 0;
  do {
    r = env->step(env->state()[1] >= 0 ? 2 : 0);
    ++steps;
  } while (!r.done());
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(steps, 200);
  EXPECT_GE(env->state()[0], 0.5);
}

}  // namespace
