#include "envs/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "envs/cognitive_radio.hpp"
#include "envs/mountain_car.hpp"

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
  const Expected expected[] = {{"CartPole-v1", 500, 2, 4}, {"MountainCar-v0", 200, 3, 2}, {"Acrobot-v1", 500, 3, 6},
                               {"SL-PQC", 20, 2, 2},       {"Cliffwalk-PQC", 20, 2, 2},   {"CognitiveRadio", 100, 4, 4}};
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
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown environment 'CartPole-v0' (known: CartPole-v1")));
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

}  // namespace
