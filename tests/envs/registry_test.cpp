#include "pqrl/envs/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/cognitive_radio.hpp"
#include "pqrl/envs/mountain_car.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Registry, MakesEveryIdInItsStandardTimeLimit) {
  struct Expected {
    const char* id;
    int limit;
    int actions;
    int dim;
  };
  const Expected expected[] = {{"CartPole-v1", 500, 2, 4},  {"MountainCar-v0", 200, 3, 2},
                               {"Acrobot-v1", 500, 3, 6},   {"SL-PQC", 20, 2, 2},
                               {"Cliffwalk-PQC", 20, 2, 2}, {"CognitiveRadio", 100, 4, 4}};
  std::vector<std::string> ids;
  for (const auto& e : expected) ids.emplace_back(e.id);
  EXPECT_EQ(pqrl::envs::env_ids(), ids);
  for (const auto& e : expected) {
    auto env = pqrl::envs::make(e.id);
    const auto* limited = dynamic_cast<const pqrl::envs::TimeLimit*>(env.get());
    ASSERT_NE(limited, nullptr) << e.id;
    EXPECT_EQ(limited->max_steps(), e.limit) << e.id;
    EXPECT_EQ(pqrl::envs::standard_time_limit(e.id), e.limit);
    EXPECT_EQ(env->id(), e.id);
    EXPECT_EQ(env->num_actions(), e.actions) << e.id;
    EXPECT_EQ(env->observation_space().dim(), e.dim) << e.id;
    EXPECT_EQ(env->reset(0).size(), e.dim) << e.id;
  }
}

TEST(Registry, OptionsReachTheEnvironment) {
  pqrl::envs::EnvOptions options;
  options.max_steps = 7;
  options.num_channels = 5;
  options.max_collisions = 3;
  auto radio = pqrl::envs::make("CognitiveRadio", options);
  EXPECT_EQ(radio->num_actions(), 5);
  const auto& limited = dynamic_cast<const pqrl::envs::TimeLimit&>(*radio);
  EXPECT_EQ(limited.max_steps(), 7);
  EXPECT_EQ(dynamic_cast<const pqrl::envs::CognitiveRadio&>(limited.inner()).max_collisions(), 3);

  options.mountain_car_reward = pqrl::envs::MountainCarReward::height;
  auto car = pqrl::envs::make("MountainCar-v0", options);
  car->reset(0);
  EXPECT_GT(car->step(1).reward, -1.0);  // −1 + height, and the height is positive
}

TEST(Registry, BadIdsAndOptionsAreNamed) {
  EXPECT_THAT([] { pqrl::envs::make("CartPole-v0"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown environment 'CartPole-v0' (known: CartPole-v1")));
  pqrl::envs::EnvOptions options;
  options.max_steps = 0;
  EXPECT_THAT([&] { pqrl::envs::make("Acrobot-v1", options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_steps 0")));
  options = {};
  options.num_channels = 1;
  EXPECT_THROW(pqrl::envs::make("CognitiveRadio", options), std::invalid_argument);
  EXPECT_EQ(pqrl::envs::parse_mountain_car_reward("height"), pqrl::envs::MountainCarReward::height);
  EXPECT_THAT([] { pqrl::envs::parse_mountain_car_reward("tall"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'tall'")));
}

TEST(Registry, SetStateThroughTheTimeLimitRestartsTheCount) {
  auto env = pqrl::envs::make("MountainCar-v0");
  env->reset(0);
  for (int i = 0; i < 150; ++i) env->step(1);
  env->set_state(Eigen::Vector2d(-0.5, 0.0));
  int steps = 0;
  pqrl::envs::StepResult r;
  do {
    r = env->step(1);
    ++steps;
  } while (!r.done());
  EXPECT_EQ(steps, 200);
  EXPECT_EQ(env->state().size(), 2);
}

// Plays `episodes` episodes of random actions (seeded) and returns every number seen.
std::vector<double> play(pqrl::envs::Env& env, std::uint64_t seed, int episodes) {
  pqrl::Rng actions(seed + 1000);
  std::vector<double> trace;
  Eigen::VectorXd obs = env.reset(seed);
  for (int e = 0; e < episodes; ++e) {
    if (e > 0) obs = env.reset();
    trace.insert(trace.end(), obs.begin(), obs.end());
    pqrl::envs::StepResult r;
    do {
      r = env.step(static_cast<int>(
          pqrl::uniform_below(actions, static_cast<std::uint64_t>(env.num_actions()))));
      trace.insert(trace.end(), r.observation.begin(), r.observation.end());
      trace.push_back(r.reward);
      trace.push_back(r.terminated);
      trace.push_back(r.truncated);
    } while (!r.done());
  }
  return trace;
}

TEST(Registry, SameSeedSameTrajectoryForEveryEnvironment) {
  for (const auto& id : pqrl::envs::env_ids()) {
    auto a = pqrl::envs::make(id), b = pqrl::envs::make(id);
    const auto first = play(*a, 17, 4);
    EXPECT_EQ(first, play(*b, 17, 4)) << id;
    // A clone taken mid-episode continues exactly like the original.
    a->reset(3);
    a->step(0);
    auto copy = a->clone();
    for (int t = 0; t < 5; ++t) {
      const auto x = a->step(0), y = copy->step(0);
      EXPECT_EQ(x.observation, y.observation) << id;
      EXPECT_EQ(x.reward, y.reward) << id;
      if (x.done()) break;
    }
  }
}

TEST(Registry, ObservationsStayInTheirSpace) {
  for (const auto& id : pqrl::envs::env_ids()) {
    auto env = pqrl::envs::make(id);
    const auto space = env->observation_space();
    pqrl::Rng actions(5);
    for (int e = 0; e < 20; ++e) {
      Eigen::VectorXd obs = env->reset(static_cast<std::uint64_t>(e));
      pqrl::envs::StepResult r;
      do {
        ASSERT_EQ(obs.size(), space.dim()) << id;
        for (Eigen::Index i = 0; i < obs.size(); ++i) {
          ASSERT_GE(obs[i], space.low[i]) << id << " component " << i;
          ASSERT_LE(obs[i], space.high[i]) << id << " component " << i;
        }
        r = env->step(static_cast<int>(
            pqrl::uniform_below(actions, static_cast<std::uint64_t>(env->num_actions()))));
        obs = r.observation;
      } while (!r.done());
    }
  }
}

}  // namespace
