#include "pqrl/envs/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/concept.hpp"
#include "pqrl/envs/cognitive_radio.hpp"
#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "pqrl/envs/dlp/deterministic_dlp.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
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

TEST(Registry, CloneIsIndependentForEveryEnvironment) {
  // Step the clone to its episode's end (or 50 steps); the original then continues
  // exactly as an untouched twin does.
  for (const auto& id : pqrl::envs::env_ids()) {
    auto original = pqrl::envs::make(id), twin = pqrl::envs::make(id);
    original->reset(11);
    twin->reset(11);
    original->step(0);
    twin->step(0);
    auto copy = original->clone();
    for (int t = 0; t < 50 && !copy->step(1).done(); ++t) {
    }
    for (int t = 0; t < 5; ++t) {
      const auto x = original->step(0), y = twin->step(0);
      EXPECT_EQ(x.observation, y.observation) << id;
      EXPECT_EQ(x.reward, y.reward) << id;
      if (x.done()) break;
    }
  }
  pqrl::envs::EnvOptions options;
  options.bits = 16;
  for (const auto& id : pqrl::envs::dlp_env_ids()) {
    auto original = pqrl::envs::make_dlp(id, options), twin = pqrl::envs::make_dlp(id, options);
    original->reset(11);
    twin->reset(11);
    auto copy = original->clone();
    EXPECT_EQ(copy->id(), id);
    for (int t = 0; t < 50 && !copy->step(1).done(); ++t) {
    }
    for (int t = 0; t < 5; ++t) {
      const auto x = original->step(0), y = twin->step(0);
      EXPECT_EQ(x.observation, y.observation) << id;
      EXPECT_EQ(x.reward, y.reward) << id;
      if (x.done()) break;
    }
  }
}

TEST(Registry, DlpEnvironmentsHaveIdsKindsAndOptions) {
  using pqrl::envs::DlpKind;
  EXPECT_EQ(pqrl::envs::dlp_env_ids(),
            (std::vector<std::string>{"SL-DLP-v0", "Cliffwalk-DLP-v0", "Deterministic-DLP-v0"}));
  const DlpKind kinds[] = {DlpKind::sl, DlpKind::cliffwalk, DlpKind::deterministic};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string id = pqrl::envs::dlp_env_ids()[i];
    auto env = pqrl::envs::make_dlp(id);
    EXPECT_EQ(env->id(), id);
    EXPECT_EQ(env->kind(), kinds[i]);
    EXPECT_EQ(env->num_actions(), 2);
    EXPECT_EQ(NTL::NumBits(env->p()), 32);  // the default bit length
    EXPECT_EQ(pqrl::envs::parse_dlp_kind(id), kinds[i]);
    EXPECT_EQ(pqrl::envs::make_dlp(pqrl::envs::dlp_kind_name(kinds[i]))->kind(), kinds[i]);
  }
  std::vector<std::string> names;
  for (const auto& o : pqrl::envs::dlp_env_options("Cliffwalk-DLP-v0")) names.push_back(o.name);
  EXPECT_EQ(names, (std::vector<std::string>{"bits", "prime", "seed", "delta", "gamma"}));
  EXPECT_EQ(pqrl::envs::dlp_env_options("Cliffwalk-DLP-v0")[1].default_value, "smooth");
  EXPECT_EQ(pqrl::envs::dlp_env_options("SL-DLP-v0").back().name, "horizon");
  EXPECT_EQ(pqrl::envs::dlp_env_options("Deterministic-DLP-v0").back().name, "k");
}

TEST(Registry, DlpOptionsReachTheEnvironment) {
  pqrl::envs::EnvOptions options;
  options.bits = 20;
  options.instance_seed = 5;
  options.prime = pqrl::envs::PrimeFamily::safe;
  options.gamma = 0.5;
  options.delta = 0.25;
  options.horizon = 3;
  options.k = 7;
  // The instance is draw_dlp_instance's, and the prime family is honoured: p = 2q + 1.
  const auto instance = pqrl::envs::draw_dlp_instance(20, pqrl::envs::PrimeFamily::safe, 5);
  auto sl = pqrl::envs::make_dlp("SL-DLP-v0", options);
  EXPECT_EQ(sl->p(), instance.group.p());
  EXPECT_EQ(sl->g(), instance.g);
  EXPECT_EQ(instance.group.factorization().size(), 2u);
  EXPECT_EQ(sl->gamma(), 0.5);
  EXPECT_EQ(dynamic_cast<const pqrl::envs::SlDlp&>(*sl).horizon(), 3);
  auto cliff = pqrl::envs::make_dlp("Cliffwalk-DLP-v0", options);
  EXPECT_EQ(dynamic_cast<const pqrl::envs::CliffwalkDlp&>(*cliff).slip_probability(), 0.25);
  auto chain = pqrl::envs::make_dlp("Deterministic-DLP-v0", options);
  EXPECT_EQ(dynamic_cast<const pqrl::envs::DeterministicDlp&>(*chain).k(), 7);
  // max_steps wraps any DLP environment in the generic time limit.
  options.max_steps = 2;
  options.delta = 1.0;
  auto limited = pqrl::envs::make_dlp("Cliffwalk-DLP-v0", options);
  ASSERT_NE(dynamic_cast<const pqrl::envs::DlpTimeLimit*>(limited.get()), nullptr);
  EXPECT_EQ(limited->kind(), pqrl::envs::DlpKind::cliffwalk);
  const auto x = limited->reset(1).x;
  const pqrl::dlp::Concept target(instance.group, instance.g, instance.s);
  // Two correct actions: the second is cut by the limit, truncated, not terminated.
  auto first = limited->step(pqrl::envs::action_of_label(target.label(x)));
  ASSERT_FALSE(first.done());
  const auto second = limited->step(pqrl::envs::action_of_label(target.label(first.observation.x)));
  EXPECT_TRUE(second.truncated);
  EXPECT_FALSE(second.terminated);
}

TEST(Registry, BadDlpIdsAndOptionsAreNamed) {
  EXPECT_THAT([] { pqrl::envs::make_dlp("Maze-DLP-v0"); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("unknown environment 'Maze-DLP-v0' (known: SL-DLP-v0")));
  EXPECT_THAT([] { pqrl::envs::make("SL-DLP-v0"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'SL-DLP-v0' is a DLP environment")));
  EXPECT_THAT([] { pqrl::envs::parse_prime_family("strong"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'strong'")));
  pqrl::envs::EnvOptions options;
  options.gamma = 1.5;
  EXPECT_THAT([&] { pqrl::envs::make_dlp("SL-DLP-v0", options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("gamma 1.5")));
  options = {};
  options.k = 0;
  EXPECT_THAT([&] { pqrl::envs::make_dlp("Deterministic-DLP-v0", options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("k 0")));
}

TEST(DlpKind, TheRewardMeaningIsThePropertyOfTheEnvironment) {
  // In every DLP environment, the label each reward reveals (env.label_from_reward) is
  // f_s(x) of the state the action was taken in, computed here from the concept.
  pqrl::envs::EnvOptions options;
  options.bits = 16;
  options.instance_seed = 3;
  options.delta = 0.5;
  options.k = 20;
  for (const auto& id : pqrl::envs::dlp_env_ids()) {
    auto env = pqrl::envs::make_dlp(id, options);
    const pqrl::envs::DlpKind kind = env->kind();
    const auto family = kind == pqrl::envs::DlpKind::cliffwalk ? pqrl::envs::PrimeFamily::smooth
                                                               : pqrl::envs::PrimeFamily::safe;
    const auto instance = pqrl::envs::draw_dlp_instance(16, family, 3);
    const pqrl::dlp::Concept target(instance.group, instance.g, instance.s);
    pqrl::Rng actions(9);
    int judged = 0;
    for (std::uint64_t episode = 0; episode < 30; ++episode) {
      auto observation = env->reset(episode);
      for (int t = 0; t < 40; ++t) {
        const int action = static_cast<int>(pqrl::uniform_below(actions, 2));
        const auto r = env->step(action);
        const bool labelled = observation.label != 0;
        if (observation.x != 0) {
          const auto label = env->label_from_reward(action, r.reward, labelled);
          if (labelled) {
            EXPECT_EQ(label, std::nullopt) << id;
            EXPECT_EQ(observation.label, target.label(observation.x)) << id;
          } else {
            ASSERT_TRUE(label.has_value()) << id;
            EXPECT_EQ(*label, target.label(observation.x)) << id;
            ++judged;
          }
        }
        observation = r.observation;
        if (r.done()) break;
      }
    }
    EXPECT_GT(judged, 25) << id;
  }
}

}  // namespace
