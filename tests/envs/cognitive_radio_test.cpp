#include "pqrl/envs/cognitive_radio.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/envs/registry.hpp"

namespace {

using pqrl::envs::CognitiveRadio;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd one_hot(int n, int k) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v[k] = 1.0;
  return v;
}

TEST(CognitiveRadio, OccupiedChannelCyclesRoundRobin) {
  for (int n = 2; n <= 5; ++n) {
    CognitiveRadio env(n);
    EXPECT_EQ(env.reset(0), one_hot(n, 0));
    for (int t = 0; t < 3 * n; ++t) {
      const auto r = env.step(0);
      EXPECT_EQ(r.observation, one_hot(n, (t + 1) % n)) << "n " << n << " t " << t;
      EXPECT_EQ(r.reward, t % n == 0 ? -1.0 : 1.0);  // channel 0 is busy at t ≡ 0 (mod n)
      EXPECT_FALSE(r.terminated);
    }
  }
}

TEST(CognitiveRadio, RewardIsPlusOneWithoutCollisionMinusOneWithOne) {
  CognitiveRadio env(4);
  env.reset();
  double total = 0;
  for (int t = 0; t < 8; ++t) {
    const int busy = t % 4;
    total += env.step((busy + 1) % 4).reward;  // always a free channel
  }
  EXPECT_EQ(total, 8.0);
  env.reset();
  EXPECT_EQ(env.step(0).reward, -1.0);  // channel 0 at t = 0
  EXPECT_EQ(env.step(1).reward, -1.0);  // channel 1 at t = 1
  EXPECT_EQ(env.step(3).reward, 1.0);   // channel 2 busy at t = 2
  EXPECT_EQ(env.state(), Eigen::Vector2d(3, 2));
}

TEST(CognitiveRadio, HorizonIs100AndTheOptimumScores100) {
  pqrl::envs::EnvOptions options;
  options.num_channels = 3;
  auto env = pqrl::envs::make("CognitiveRadio", options);
  EXPECT_EQ(env->num_actions(), 3);
  EXPECT_EQ(env->observation_space().dim(), 3);
  Eigen::VectorXd obs = env->reset(0);
  double total = 0;
  int steps = 0;
  pqrl::envs::StepResult r;
  do {
    int busy = 0;
    obs.maxCoeff(&busy);
    r = env->step((busy + 1) % 3);
    total += r.reward;
    obs = r.observation;
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 100);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(total, 100.0);
}

TEST(CognitiveRadio, OptionalCollisionLimitTerminates) {
  CognitiveRadio env(2, 3);
  env.reset();
  EXPECT_FALSE(env.step(0).terminated);  // collision 1
  EXPECT_FALSE(env.step(0).terminated);  // free (channel 1 busy)
  EXPECT_FALSE(env.step(0).terminated);  // collision 2
  const auto r = env.step(0);            // free
  EXPECT_FALSE(r.terminated);
  const auto last = env.step(0);  // collision 3
  EXPECT_TRUE(last.terminated);
  EXPECT_EQ(last.reward, -1.0);
  EXPECT_THAT([&] { env.step(1); }, ThrowsMessage<std::logic_error>(HasSubstr("CognitiveRadio")));
}

TEST(CognitiveRadio, BadArgumentsAreRejected) {
  EXPECT_THAT([] { CognitiveRadio(1); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("1 channels")));
  EXPECT_THAT([] { CognitiveRadio(3, -1); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_collisions -1")));
  CognitiveRadio env(3);
  EXPECT_THROW(env.step(0), std::logic_error);
  env.reset();
  EXPECT_THAT([&] { env.step(3); }, ThrowsMessage<std::out_of_range>(
                                        HasSubstr("CognitiveRadio: action 3 outside [0, 3)")));
  EXPECT_THAT([&] { env.set_state(Eigen::Vector2d(1.5, 0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a non-negative integer")));
  EXPECT_THAT([&] { env.set_state(Eigen::Vector2d(2, 3)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("3 collisions in only 2 steps")));
}

TEST(CognitiveRadio, SetStateResumesAtAGivenStep) {
  CognitiveRadio env(5);
  EXPECT_EQ(env.set_state(Eigen::Vector2d(7, 1)), one_hot(5, 2));
  EXPECT_EQ(env.step(2).reward, -1.0);
  EXPECT_EQ(env.state(), Eigen::Vector2d(8, 2));
}

}  // namespace
