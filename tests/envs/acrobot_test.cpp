// Acrobot-v1 against values derived by hand from Gymnasium's "book" equations
// (/work/shared/facts/classic_control.md). The RK4 step is checked bit for bit against a
// second implementation in classic_control_reference_test.cpp.
#include "pqrl/envs/acrobot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pqrl/envs/registry.hpp"

namespace {

using pqrl::envs::Acrobot;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
constexpr double pi = std::numbers::pi;

Eigen::VectorXd vec(double a, double b, double c, double d) {
  Eigen::VectorXd v(4);
  v << a, b, c, d;
  return v;
}

TEST(Acrobot, DerivativesAtRestWithTorqueMatchHandDerivation) {
  // θ = θ̇ = 0, torque +1: d1 = 0.25 + (1 + 0.25 + 1) + 1 + 1 = 4.5, d2 = 0.25 + 0.5 + 1 = 1.75,
  // φ1, φ2 ∝ cos(−π/2) ≈ 0; θ̈2 = 1/(0.25 + 1 − 1.75²/4.5) = 1/(41/72) = 72/41,
  // θ̈1 = −1.75·(72/41)/4.5 = −28/41.
  const auto d = Acrobot::derivatives({0, 0, 0, 0, 1.0});
  EXPECT_EQ(d[0], 0.0);
  EXPECT_EQ(d[1], 0.0);
  EXPECT_NEAR(d[2], -28.0 / 41.0, 1e-14);
  EXPECT_NEAR(d[3], 72.0 / 41.0, 1e-14);
  EXPECT_EQ(d[4], 0.0);
}

TEST(Acrobot, DerivativesOfTheHorizontalArmMatchHandDerivation) {
  // θ1 = π/2, θ2 = 0, at rest, no torque: φ2 = 0.5·9.8 = 4.9, φ1 = 1.5·9.8 + 4.9 = 19.6;
  // θ̈2 = (1.75/4.5·19.6 − 4.9)/(41/72) = (49/18)/(41/72) = 196/41;
  // θ̈1 = −(1.75·196/41 + 19.6)/4.5 = −1274/205. Velocities pass through.
  const auto d = Acrobot::derivatives({pi / 2, 0, 0.25, -0.5, 0.0});
  EXPECT_EQ(d[0], 0.25);
  EXPECT_EQ(d[1], -0.5);
  // With θ̇ ≠ 0 the Coriolis terms carry sin θ2 = 0, so they vanish too.
  EXPECT_NEAR(d[3], 196.0 / 41.0, 1e-13);
  EXPECT_NEAR(d[2], -1274.0 / 205.0, 1e-13);
}

TEST(Acrobot, AnglesAreWrappedIntoMinusPiPi) {
  // θ1 just below π turning forward passes π: the stored angle is wrapped by −2π.
  Acrobot env;
  env.set_state(vec(pi - 0.01, -pi + 0.01, 1.0, -1.0));
  env.step(1);
  const Eigen::VectorXd s = env.state();
  EXPECT_GE(s[0], -pi);
  EXPECT_LE(s[0], pi);
  EXPECT_LT(s[0], -pi + 0.5);  // went past π and came back around
  EXPECT_GT(s[1], pi - 0.5);   // θ2 went past −π the other way
  // Several turns are unwound too: a set state of 7π (not wrapped by set_state) at rest.
  env.set_state(vec(7 * pi, 0, 0, 0));
  env.step(1);
  EXPECT_GE(env.state()[0], -pi);
  EXPECT_LE(env.state()[0], pi);
  EXPECT_NEAR(std::abs(env.state()[0]), pi, 0.05);
}

TEST(Acrobot, VelocitiesAreClippedTo4PiAnd9Pi) {
  Acrobot env;
  env.set_state(vec(0, 0, 20.0, -40.0));
  env.step(1);
  EXPECT_EQ(env.state()[2], 4 * pi);
  EXPECT_EQ(env.state()[3], -9 * pi);
  EXPECT_EQ(Acrobot::max_vel_1, 4 * pi);
  EXPECT_EQ(Acrobot::max_vel_2, 9 * pi);
}

TEST(Acrobot, RewardIsMinusOneAndZeroOnTheTerminalStep) {
  Acrobot env;
  env.set_state(vec(0, 0, 0, 0));
  auto r = env.step(1);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminated);
  // Upside down (θ1 = π): −cos θ1 − cos(θ1 + θ2) = 2 > 1 after one small step.
  env.set_state(vec(pi, 0, 0, 0));
  r = env.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_THAT([&] { env.step(1); }, ThrowsMessage<std::logic_error>(HasSubstr("Acrobot-v1")));
  // Just below the line: θ1 = π/2, θ2 = 0 gives −0 − cos(π/2) ≈ 0, not terminal.
  env.set_state(vec(pi / 2, 0, 0, 0));
  EXPECT_FALSE(env.step(1).terminated);
}

TEST(Acrobot, ObservationIsCosSinAndVelocitiesAsFloat32) {
  Acrobot env;
  const Eigen::VectorXd obs = env.set_state(vec(0.3, -1.1, 0.7, -2.5));
  ASSERT_EQ(obs.size(), 6);
  EXPECT_EQ(obs[0], static_cast<double>(static_cast<float>(std::cos(0.3))));
  EXPECT_EQ(obs[1], static_cast<double>(static_cast<float>(std::sin(0.3))));
  EXPECT_EQ(obs[2], static_cast<double>(static_cast<float>(std::cos(-1.1))));
  EXPECT_EQ(obs[3], static_cast<double>(static_cast<float>(std::sin(-1.1))));
  EXPECT_EQ(obs[4], static_cast<double>(0.7f));
  EXPECT_EQ(obs[5], static_cast<double>(-2.5f));
  const auto space = env.observation_space();
  EXPECT_EQ(space.high[0], 1.0);
  EXPECT_EQ(space.high[4], static_cast<double>(static_cast<float>(4 * pi)));
  EXPECT_EQ(space.low[5], -static_cast<double>(static_cast<float>(9 * pi)));
}

TEST(Acrobot, ResetIsFloat32RoundedUniformInRange) {
  Acrobot env;
  env.reset(8);
  for (int i = 0; i < 1000; ++i) {
    env.reset();
    for (int k = 0; k < 4; ++k) {
      const double x = env.state()[k];
      ASSERT_GE(x, -0.1);
      ASSERT_LE(x, 0.1);
      ASSERT_EQ(x, static_cast<double>(static_cast<float>(x)));
    }
  }
  Acrobot a, b;
  EXPECT_EQ(a.reset(21), b.reset(21));
  EXPECT_NE(a.reset(21), a.reset(22));
}

TEST(Acrobot, BadActionsAreOutOfRange) {
  Acrobot env;
  env.reset(0);
  EXPECT_THAT([&] { env.step(3); },
              ThrowsMessage<std::out_of_range>(HasSubstr("Acrobot-v1: action 3 outside [0, 3)")));
  EXPECT_THAT([&] { env.step(-2); }, ThrowsMessage<std::out_of_range>(HasSubstr("action -2")));
}

TEST(Acrobot, TimeLimitTruncatesAt500) {
  // No torque from near rest never swings up: truncated at 500.
  auto env = pqrl::envs::make("Acrobot-v1");
  env->reset(0);
  int steps = 0;
  pqrl::envs::StepResult r;
  do {
    r = env->step(1);
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 500);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);
}

TEST(Acrobot, PumpingEnergySwingsUp) {
  // Torque along the elbow's velocity θ̇2 pumps energy in; the tip rises above the line
  // well within 500 steps (74 from this seed's start).
  auto env = pqrl::envs::make("Acrobot-v1");
  env->reset(0);
  pqrl::envs::StepResult r;
  do {
    r = env->step(env->state()[3] >= 0 ? 2 : 0);
  } while (!r.done());
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.reward, 0.0);
}

}  // namespace
