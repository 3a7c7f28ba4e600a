// The trainer with the real PQC policies and environments (learners/policies, envs).
#include <gtest/gtest.h>

#include <filesystem>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace {

namespace policies = pqrl::learners::policies;
using pqrl::learners::rl::ReinforceTrainer;
using pqrl::learners::rl::TrainerConfig;

std::unique_ptr<pqrl::learners::Policy> preset_policy(const std::string& name, int depth) {
  pqrl::Rng init(21);
  return policies::make_pqc_policy(policies::preset_model(name, depth), init);
}

TrainerConfig cartpole_config() {
  TrainerConfig config;
  config.episodes = 40;
  config.batch_size = 10;
  config.learning_rates = {{"phi", 0.01}, {"theta", 0.01}, {"lambda", 0.1}, {"w", 0.1}};
  config.observation_scale = Eigen::Vector4d(2.4, 2.5, 0.21, 2.5);
  config.final_beta = 1.5;
  config.seed = 77;
  return config;
}

void expect_same_curve(const ReinforceTrainer& a, const ReinforceTrainer& b) {
  ASSERT_EQ(a.curve().size(), b.curve().size());
  for (std::size_t k = 0; k < a.curve().size(); ++k) {
    EXPECT_EQ(a.curve()[k].episode_return, b.curve()[k].episode_return) << k;
    EXPECT_EQ(a.curve()[k].beta, b.curve()[k].beta) << k;
  }
  EXPECT_EQ(a.policy().parameters(), b.policy().parameters());
}

TEST(ReinforcePqc, SoftmaxCartPoleIsIdenticalForOneAndTwoThreadsAndAnnealsBeta) {
  const auto env = pqrl::envs::make("CartPole-v1");
  const auto policy = preset_policy("cartpole-softmax", 1);
  TrainerConfig config = cartpole_config();
  ReinforceTrainer one(*env, *policy, config);
  one.run();
  config.threads = 2;
  ReinforceTrainer two(*env, *policy, config);
  two.run();
  expect_same_curve(one, two);
  EXPECT_DOUBLE_EQ(one.policy().beta(), 1.5);
  EXPECT_DOUBLE_EQ(one.curve().front().beta, 1.0);
  EXPECT_NE(one.policy().parameters(), policy->parameters());
}

TEST(ReinforcePqc, RawCartPoleResumesExactlyAndRecordsBetaOne) {
  namespace fs = std::filesystem;
  const fs::path file =
      fs::temp_directory_path() / ("pqrl_reinforce_pqc_" + std::to_string(::getpid()) + ".json");
  const auto env = pqrl::envs::make("CartPole-v1");
  const auto policy = preset_policy("cartpole-raw", 1);
  TrainerConfig config = cartpole_config();
  config.learning_rates.erase("w");  // RAW-PQC has no observable weights
  ReinforceTrainer whole(*env, *policy, config);
  whole.run();
  for (const auto& r : whole.curve()) EXPECT_EQ(r.beta, 1.0);
  {
    ReinforceTrainer killed(*env, *policy, config);
    pqrl::learners::rl::RunOptions options;
    options.checkpoint_every_batches = 2;
    options.checkpoint_file = file;
    options.max_batches = 3;
    killed.run(options);
  }
  ReinforceTrainer resumed(*env, *policy, config);
  resumed.restore(pqrl::learners::rl::read_checkpoint(file));
  EXPECT_EQ(resumed.batches_done(), 2);
  resumed.run();
  expect_same_curve(whole, resumed);
  fs::remove(file);
}

TEST(ReinforcePqc, BaselineRunOnMountainCarIsReproducible) {
  pqrl::envs::EnvOptions options;
  options.mountain_car_reward = pqrl::envs::MountainCarReward::height;
  const auto env = pqrl::envs::make("MountainCar-v0", options);
  const auto policy = preset_policy("mountaincar-softmax", 4);
  TrainerConfig config;
  config.episodes = 20;
  config.baseline = true;
  config.final_beta = 1.5;
  config.observation_scale = Eigen::Vector2d(1.2, 0.07);
  config.seed = 3;
  ReinforceTrainer a(*env, *policy, config);
  a.run();
  ReinforceTrainer b(*env, *policy, config);
  b.run();
  expect_same_curve(a, b);
  EXPECT_NE(a.baseline().coefficients(), Eigen::VectorXd::Zero(a.baseline().num_features()));
  // Episodes last at most 200 steps, and −1 + height(p) lies in [−0.9, 0) per step.
  for (const auto& r : a.curve()) {
    EXPECT_LE(r.length, 200);
    EXPECT_GE(r.episode_return, -0.9 * r.length - 1e-9);
    EXPECT_LE(r.episode_return, 0.0);
  }
}

}  // namespace
