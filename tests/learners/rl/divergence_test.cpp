// Training that diverges (a learning rate of 1e308) stops with TrainingDiverged naming
// the parameter group and the batch, and keeps nothing of the diverged batch: the
// trainer, and so every checkpoint it writes, holds only finite parameters.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/json_read.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "test_envs.hpp"

namespace {

namespace fs = std::filesystem;
using pqrl::Rng;
using pqrl::learners::policies::Activation;
using pqrl::learners::policies::DnnConfig;
using pqrl::learners::policies::DnnPolicy;
using pqrl::learners::rl::ReinforceTrainer;
using pqrl::learners::rl::TrainerConfig;
using pqrl::learners::rl::TrainingDiverged;
using pqrl::testing::Chain;
using ::testing::HasSubstr;

TrainerConfig diverging_config() {
  TrainerConfig config;
  config.episodes = 200;
  config.batch_size = 5;
  config.gamma = 0.9;
  config.seed = 7;
  config.learning_rates = {{"weights", 1e308}};
  return config;
}

DnnPolicy net() {
  Rng rng(5);
  return DnnPolicy(DnnConfig{4, {3}, 2, Activation::tanh, 1.0}, rng);
}

TEST(TrainingDivergence, StopsNamingTheGroupAndKeepsTheLastFiniteState) {
  Chain env;
  ReinforceTrainer trainer(env, net(), diverging_config());
  nlohmann::json before;
  long batches_before = 0;
  std::string message;
  try {
    while (!trainer.finished()) {
      before = trainer.checkpoint_json();
      batches_before = trainer.batches_done();
      trainer.train_batch();
    }
  } catch (const TrainingDiverged& e) {
    message = e.what();
    EXPECT_EQ(e.group(), "weights");
    EXPECT_EQ(e.batch(), batches_before + 1);
    EXPECT_TRUE(e.quantity() == "gradient" || e.quantity() == "parameters") << e.quantity();
  }
  // Before the check, a rate of 1e308 ran to the end with parameters inf or nan.
  ASSERT_FALSE(message.empty()) << "training with a learning rate of 1e308 did not diverge";
  EXPECT_THAT(message, HasSubstr("training diverged: the "));
  EXPECT_THAT(message, HasSubstr("of parameter group 'weights'"));
  EXPECT_THAT(message, HasSubstr(fmt::format("at batch {}", batches_before + 1)));
  EXPECT_THAT(message, ::testing::Not(HasSubstr("::")));
  // Nothing of the diverged batch was kept: same counters, parameters, RNG, curve.
  EXPECT_TRUE(trainer.policy().parameters().allFinite());
  EXPECT_EQ(trainer.batches_done(), batches_before);
  nlohmann::json after = trainer.checkpoint_json();
  before.erase("wall_seconds");
  after.erase("wall_seconds");
  EXPECT_EQ(after, before);
  EXPECT_THROW(trainer.train_batch(), TrainingDiverged);  // the same batch, the same outcome
  std::cout << "[ info ] diverged at batch " << batches_before + 1 << '\n';
}

TEST(TrainingDivergence, RunKeepsTheLastFiniteCheckpointOnDisk) {
  const fs::path dir =
      fs::temp_directory_path() / ("pqrl_divergence_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Chain env;
  TrainerConfig config = diverging_config();
  config.learning_rates = {{"weights", 8e307}};  // finite steps first, then overflow
  ReinforceTrainer trainer(env, net(), config);
  pqrl::learners::rl::RunOptions options;
  options.checkpoint_every_batches = 1;
  options.checkpoint_file = dir / "checkpoint.json";
  EXPECT_THROW(trainer.run(options), TrainingDiverged);
  std::cout << "[ info ] diverged after " << trainer.batches_done() << " batches\n";
  ASSERT_GT(trainer.batches_done(), 0) << "diverged before the first checkpoint";
  {
    const auto ck = pqrl::learners::rl::read_checkpoint(dir / "checkpoint.json");
    EXPECT_EQ(ck.at("batches_done"), trainer.batches_done());
    for (const auto& p : ck.at("parameters")) EXPECT_TRUE(p.is_number()) << p.dump();
    // It resumes: a fresh trainer restores it.
    ReinforceTrainer resumed(env, net(), config);
    resumed.restore(ck);
    EXPECT_EQ(resumed.batches_done(), trainer.batches_done());
  }
  fs::remove_all(dir);
}

TEST(TrainingDivergence, OrdinaryRatesNeverTriggerIt) {
  Chain env;
  TrainerConfig config = diverging_config();
  config.learning_rates = {{"weights", 0.01}};
  ReinforceTrainer trainer(env, net(), config);
  EXPECT_NO_THROW(trainer.run());
  EXPECT_TRUE(trainer.finished());
}

}  // namespace
