// CartPole-v1 against values derived by hand from Gymnasium's equations
// (/work/shared/facts/classic_control.md). Multi-step bit-for-bit checks against a
// second implementation live in classic_control_reference_test.cpp.
#include "pqrl/envs/cart_pole.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pqrl/envs/registry.hpp"

namespace {

using pqrl::envs::CartPole;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

TEST(CartPole, FirstStepFromRestMatchesHandDerivation) {
  // From s = 0 with F = +10: temp = 10/1.1 = 100/11; θ̈ = −temp / (0.5·(4/3 − 0.1/1.1))
  // = −(100/11)/(41/66) = −600/41; ẍ = temp − 0.05·θ̈/1.1 = 100/11 + 300/451 = 4400/451.
  // Euler: x and θ keep their old (zero) velocities' contribution, so stay exactly 0;
  // ẋ = 0.02·4400/451 = 88/451, θ̇ = 0.02·(−600/41) = −12/41.
  CartPole env;
  env.set_state(vec({0, 0, 0, 0}));
  const auto r = env.step(1);
  const Eigen::VectorXd s = env.state();
  EXPECT_EQ(s[0], 0.0);
  EXPECT_NEAR(s[1], 88.0 / 451.0, 1e-16);
  EXPECT_EQ(s[2], 0.0);
  EXPECT_NEAR(s[3], -12.0 / 41.0, 1e-16);
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.truncated);
  // Action 0 pushes with −10 N: the mirror image.
  env.set_state(vec({0, 0, 0, 0}));
  env.step(0);
  EXPECT_NEAR(env.state()[1], -88.0 / 451.0, 1e-16);
  EXPECT_NEAR(env.state()[3], 12.0 / 41.0, 1e-16);
}

TEST(CartPole, PositionsAdvanceWithTheOldVelocities) {
  // x ← x + τ·ẋ and θ ← θ + τ·θ̇ use the velocities before this step's update.
  CartPole env;
  env.set_state(vec({0.1, 0.2, 0.05, -0.3}));
  env.step(1);
  EXPECT_EQ(env.state()[0], 0.1 + 0.02 * 0.2);
  EXPECT_EQ(env.state()[2], 0.05 + 0.02 * -0.3);
}

TEST(CartPole, FirstStepAtAnAngleMatchesHandDerivation) {
  // θ = π/2 (pole horizontal), θ̇ = 0, F = −10: c = cos(π/2) ≈ 6e-17, s = 1.
  // temp = −10/1.1; θ̈ = (9.8 − c·temp)/(0.5·4/3) ≈ 9.8·1.5 = 14.7; ẍ ≈ temp = −100/11.
  CartPole env;
  env.set_state(vec({0, 0, std::numbers::pi / 2, 0}));
  env.step(0);
  EXPECT_NEAR(env.state()[1], 0.02 * (-100.0 / 11.0), 1e-15);
  EXPECT_NEAR(env.state()[3], 0.02 * 14.7, 1e-15);
}

TEST(CartPole, TerminatesOutsideEachBoundWithRewardOne) {
  CartPole env;
  const double thr = 12 * 2 * std::numbers::pi / 360;
  EXPECT_EQ(CartPole::theta_threshold_radians, thr);
  struct Case {
    Eigen::VectorXd state;
    bool terminated;
  };
  const Case cases[] = {
      {vec({2.39, 1.0, 0, 0}), true},    // x = 2.41 > 2.4
      {vec({-2.39, -1.0, 0, 0}), true},  // x = −2.41 < −2.4
      {vec({2.4, 0.0, 0, 0}), false},    // x = 2.4 exactly: not beyond
      {vec({0, 0, thr, 1.0}), true},     // θ = thr + 0.02
      {vec({0, 0, -thr, -1.0}), true},   // θ = −thr − 0.02
      {vec({0, 0, thr - 0.03, 1.0}), false},
  };
  for (const auto& c : cases) {
    env.set_state(c.state);
    const auto r = env.step(1);
    EXPECT_EQ(r.terminated, c.terminated) << c.state.transpose();
    EXPECT_EQ(r.reward, 1.0);
    EXPECT_FALSE(r.truncated);
  }
}

TEST(CartPole, StepAfterTheEndAndBeforeResetThrowLogicError) {
  CartPole env;
  EXPECT_THAT([&] { env.step(0); }, ThrowsMessage<std::logic_error>(HasSubstr("CartPole-v1")));
  env.set_state(vec({2.39, 1.0, 0, 0}));
  ASSERT_TRUE(env.step(1).terminated);
  EXPECT_THAT([&] { env.step(1); }, ThrowsMessage<std::logic_error>(HasSubstr("call reset()")));
  env.reset(3);
  EXPECT_NO_THROW(env.step(1));
}

TEST(CartPole, BadActionsAreOutOfRangeAndNameTheAction) {
  CartPole env;
  env.reset(1);
  EXPECT_THAT([&] { env.step(2); },
              ThrowsMessage<std::out_of_range>(HasSubstr("CartPole-v1: action 2 outside [0, 2)")));
  EXPECT_THAT([&] { env.step(-1); }, ThrowsMessage<std::out_of_range>(HasSubstr("action -1")));
  EXPECT_NO_THROW(env.step(0));  // a rejected action does not end the episode
}

TEST(CartPole, ResetDrawsEachComponentInTheGymnasiumRange) {
  CartPole env;
  env.reset(11);
  Eigen::VectorXd low = Eigen::VectorXd::Constant(4, 1.0),
                  high = Eigen::VectorXd::Constant(4, -1.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXd obs = env.reset();
    const Eigen::VectorXd s = env.state();
    for (int k = 0; k < 4; ++k) {
      ASSERT_GE(s[k], -0.05);
      ASSERT_LT(s[k], 0.05);
      ASSERT_EQ(obs[k], static_cast<double>(static_cast<float>(s[k])));
    }
    low = low.cwiseMin(s);
    high = high.cwiseMax(s);
  }
  // 2000 uniform draws leave a gap of more than 0.001 at an end with probability ~2e-9.
  EXPECT_LT(low.maxCoeff(), -0.049);
  EXPECT_GT(high.minCoeff(), 0.049);
}

TEST(CartPole, SameSeedSameTrajectoryAndResetContinuesTheStream) {
  auto run = [](CartPole& env, std::uint64_t seed) {
    std::vector<double> trace;
    Eigen::VectorXd obs = env.reset(seed);
    for (int t = 0; t < 30; ++t) {
      const auto r = env.step(t % 3 == 0 ? 1 : 0);
      trace.insert(trace.end(), r.observation.begin(), r.observation.end());
      if (r.terminated) break;
    }
    return trace;
  };
  CartPole a, b;
  EXPECT_EQ(run(a, 5), run(b, 5));
  EXPECT_NE(run(a, 5), run(a, 6));
  CartPole c;
  const Eigen::VectorXd first = c.reset(9);
  const Eigen::VectorXd second = c.reset();
  EXPECT_NE(first, second);
  EXPECT_EQ(c.reset(9), first);
  EXPECT_EQ(c.reset(), second);
}

TEST(CartPole, ObservationIsTheFloat32StateAndSpaceIsGymnasiums) {
  CartPole env;
  const Eigen::VectorXd obs = env.set_state(vec({0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(obs[0], static_cast<double>(0.1f));
  EXPECT_NE(obs[0], 0.1);
  EXPECT_EQ(env.state()[0], 0.1);  // the float64 state is kept
  const auto space = env.observation_space();
  ASSERT_EQ(space.dim(), 4);
  EXPECT_EQ(space.high[0], static_cast<double>(4.8f));
  EXPECT_TRUE(std::isinf(space.high[1]));
  EXPECT_EQ(space.high[2],
            static_cast<double>(static_cast<float>(2 * CartPole::theta_threshold_radians)));
  EXPECT_EQ(space.low[0], -space.high[0]);
  EXPECT_EQ(env.num_actions(), 2);
}

TEST(CartPole, SetStateRejectsBadStates) {
  CartPole env;
  EXPECT_THAT(
      [&] {
        env.set_state(vec({0, 0, 0}));
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("state has 3 components, expected 4")));
  EXPECT_THAT(
      [&] {
        env.set_state(vec({0, 0, NAN, 0}));
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("component 2 is nan")));
}

TEST(CartPole, TimeLimitTruncatesAt500) {
  // A linear controller (push toward the side the pole falls to) balances for 500 steps,
  // so the registry's TimeLimit ends the episode with truncated and not terminated.
  auto env = pqrl::envs::make("CartPole-v1");
  env->reset(0);
  int steps = 0;
  pqrl::envs::StepResult r;
  do {
    const Eigen::VectorXd s = env->state();
    r = env->step(s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0 ? 1 : 0);
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 500);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_THROW(env->step(0), std::logic_error);
}

}  // namespace
