// Trainer configs and checkpoints as a disk or a person may corrupt them: numbers never
// narrowed, unknown fields refused, tampered counters and optimizer states refused, and a
// refused restore changes nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "test_envs.hpp"

namespace {

// PREFIX, then `depth` nested empty arrays, then SUFFIX (built by append: GCC 12 warns
// falsely about operator+ on long temporaries).
std::string deep_json(const std::string& prefix, int depth, const std::string& suffix) {
  std::string out = prefix;
  out.append(static_cast<std::size_t>(depth), '[');
  out.append(static_cast<std::size_t>(depth), ']');
  out += suffix;
  return out;
}

namespace fs = std::filesystem;
using pqrl::Rng;
using pqrl::learners::policies::Activation;
using pqrl::learners::policies::DnnConfig;
using pqrl::learners::policies::DnnPolicy;
using pqrl::learners::rl::ReinforceTrainer;
using pqrl::learners::rl::TrainerConfig;
using pqrl::testing::Chain;
using ::testing::HasSubstr;
using ::testing::Not;

TrainerConfig config_under_test() {
  TrainerConfig config;
  config.episodes = 20;
  config.batch_size = 5;
  config.gamma = 0.9;
  config.final_beta = 2.0;
  config.baseline = true;
  config.adam.amsgrad = true;
  config.seed = 99;
  return config;
}

DnnPolicy net() {
  Rng rng(5);
  return DnnPolicy(DnnConfig{4, {3}, 2, Activation::tanh, 1.0}, rng);
}

void expect_plain(const std::string& message) {
  EXPECT_THAT(message, Not(HasSubstr("::"))) << message;
  EXPECT_THAT(message, Not(HasSubstr("json.exception"))) << message;
}

std::string config_refusal(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = pqrl::learners::rl::to_json(config_under_test());
  edit(j);
  try {
    (void)pqrl::learners::rl::trainer_config_from_json(j);
  } catch (const std::invalid_argument& e) {
    expect_plain(e.what());
    return e.what();
  }
  ADD_FAILURE() << j.dump();
  return {};
}

TEST(TrainerConfigReading, RoundTripIsExact) {
  TrainerConfig c = config_under_test();
  c.learning_rates = {{"weights", 0.125}};
  c.observation_scale = Eigen::Vector4d(2.4, 2.5, 0.21, 2.5);
  const auto j = pqrl::learners::rl::to_json(c);
  const auto back = pqrl::learners::rl::trainer_config_from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(pqrl::learners::rl::to_json(back).dump(), j.dump());
}

TEST(TrainerConfigReading, NarrowingAndUnknownFieldsAreRefused) {
  EXPECT_THAT(config_refusal([](auto& j) { j["batch_size"] = 4294967301LL; }),
              HasSubstr("trainer config: field 'batch_size' is not an integer"));
  EXPECT_THAT(config_refusal([](auto& j) { j["episodes"] = 10.5; }),
              HasSubstr("field 'episodes' is not an integer"));
  EXPECT_THAT(config_refusal([](auto& j) { j["seed"] = -1; }),
              HasSubstr("field 'seed' is not an integer"));
  EXPECT_THAT(config_refusal([](auto& j) { j["max_episode_steps"] = 1e30; }),
              HasSubstr("field 'max_episode_steps' is not an integer"));
  EXPECT_THAT(config_refusal([](auto& j) { j["episodez"] = 10; }),
              HasSubstr("trainer config: unknown field 'episodez'"));
  EXPECT_THAT(config_refusal([](auto& j) { j["adam"]["beta3"] = 0.5; }),
              HasSubstr("unknown field 'adam.beta3'"));
  EXPECT_THAT(config_refusal([](auto& j) { j.erase("gamma"); }),
              HasSubstr("trainer config: missing field 'gamma'"));
  EXPECT_THAT(config_refusal([](auto& j) { j["learning_rates"]["phi"] = "fast"; }),
              HasSubstr("field 'learning_rates.phi' has the wrong type: expected a number"));
  EXPECT_THAT(config_refusal([](auto& j) { j["baseline"] = 1; }),
              HasSubstr("field 'baseline' has the wrong type: expected true or false"));
  EXPECT_THAT(config_refusal([](auto& j) { j["batch_size"] = 0; }),
              HasSubstr("trainer config: batch_size 0 must be at least 1"));
}

// A checkpoint after 2 of 4 batches.
nlohmann::json checkpoint_after_two_batches() {
  Chain env;
  ReinforceTrainer t(env, net(), config_under_test());
  t.train_batch();
  t.train_batch();
  return nlohmann::json::parse(t.checkpoint_json({{"checkpoint_every_batches", 1}}).dump());
}

std::string restore_refusal(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json ck = checkpoint_after_two_batches();
  edit(ck);
  Chain env;
  ReinforceTrainer t(env, net(), config_under_test());
  const Eigen::VectorXd before = t.policy().parameters();
  try {
    t.restore(ck);
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(t.episodes_done(), 0) << "a refused restore changes nothing";
    EXPECT_EQ(t.batches_done(), 0);
    EXPECT_EQ(t.optimizer().steps(), 0);
    EXPECT_EQ(t.policy().parameters(), before);
    expect_plain(e.what());
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST(CheckpointReading, AnUntouchedCheckpointResumes) {
  const auto ck = checkpoint_after_two_batches();
  Chain env;
  ReinforceTrainer t(env, net(), config_under_test());
  t.restore(ck);
  EXPECT_EQ(t.episodes_done(), 10);
  EXPECT_EQ(t.batches_done(), 2);
  t.run();
  EXPECT_EQ(t.episodes_done(), 20);
}

TEST(CheckpointReading, TamperedCountersAreRefused) {
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["episodes_done"] = 21; }),
              HasSubstr("checkpoint: field 'episodes_done' = 21 is outside [0, 20]"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["episodes_done"] = 4294967306LL; }),
              HasSubstr("field 'episodes_done' = 4294967306 is outside [0, 20]"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["batches_done"] = -1; }),
              HasSubstr("checkpoint: field 'batches_done' = -1 is outside [0, 4]"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["batches_done"] = 3; }),
              HasSubstr("field 'batches_done' = 3 does not match 10 episodes in batches of 5"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["episodes_done"] = 9; }),
              HasSubstr("checkpoint says 9 episodes done but its curve has 10"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["curve"][3][0] = 7; }),
              HasSubstr("field 'curve[3][0]' = 7 must be 4"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["curve"][3][2] = 2.5; }),
              HasSubstr("field 'curve[3][2]' is not an integer"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["wall_seconds"] = -3.0; }),
              HasSubstr("field 'wall_seconds' must be finite and >= 0"));
  EXPECT_THAT(restore_refusal([](auto& ck) {
                ck["rng_state"] = {0, 0, 0, 0};
              }),
              HasSubstr("field 'rng_state' is all zero"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["rng_state"][2] = -5; }),
              HasSubstr("field 'rng_state[2]' is not an integer"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["beta"] = 0.0; }),
              HasSubstr("field 'beta' must be positive and finite"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["extra"] = 1; }),
              HasSubstr("checkpoint: unknown field 'extra'"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["config"]["episodez"] = 1; }),
              HasSubstr("unknown field 'config.episodez'"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["format"] = "pqrl-reinforce-checkpoint-0"; }),
              HasSubstr("field 'format' must be \"pqrl-reinforce-checkpoint-1\""));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck.erase("curve"); }),
              HasSubstr("checkpoint: missing field 'curve'"));
}

TEST(CheckpointReading, TamperedOptimizerStatesAreRefused) {
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["t"] = -1; }),
              HasSubstr("checkpoint: field 'optimizer.t' = -1 is outside [0, "));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["t"] = 3; }),
              HasSubstr("field 'optimizer' has taken 3 steps, the checkpoint 2 batches"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["v"][1] = -0.5; }),
              HasSubstr("field 'optimizer.v[1]' = -0.5 must be finite and >= 0"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["v_max"][0] = -1e-300; }),
              HasSubstr("field 'optimizer.v_max[0]' = -1e-300 must be finite and >= 0"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["m"].push_back(0.0); }),
              HasSubstr("field 'optimizer.m' has 24 entries, expected 23"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["optimizer"]["lr"] = 1; }),
              HasSubstr("unknown field 'optimizer.lr'"));
  EXPECT_THAT(restore_refusal([](auto& ck) { ck["parameters"][0] = "x"; }),
              HasSubstr("field 'parameters[0]' has the wrong type: expected a number"));
}

struct CheckpointFiles : ::testing::Test {
  fs::path dir =
      fs::temp_directory_path() / ("pqrl_checkpoint_reading_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  static std::string refusal(const fs::path& file) {
    try {
      (void)pqrl::learners::rl::read_checkpoint(file);
    } catch (const std::exception& e) {
      expect_plain(e.what());
      return e.what();
    }
    ADD_FAILURE() << file;
    return {};
  }
};

TEST_F(CheckpointFiles, DeepTornAndSpecialFilesAreRefused) {
  const fs::path file = dir / "checkpoint.json";
  pqrl::write_file_atomically(file, checkpoint_after_two_batches().dump());
  EXPECT_EQ(pqrl::learners::rl::read_checkpoint(file).at("batches_done"), 2);
  pqrl::write_file_atomically(file, deep_json("{\"run\": ", 100000, "}"));
  EXPECT_THAT(refusal(file),
              HasSubstr("checkpoint '" + file.string() + "' nests arrays or objects deeper"));
  pqrl::write_file_atomically(file, R"({"format": "pqrl-reinforce-checkpoint-1", "curve": [[1, )");
  EXPECT_THAT(refusal(file), HasSubstr("checkpoint '" + file.string() +
                                       "' is not valid JSON: unexpected end of input"));
  pqrl::write_file_atomically(file, "[1, 2]");
  EXPECT_THAT(refusal(file), HasSubstr("expected a JSON object, not [1,2]"));
  pqrl::write_file_atomically(file, R"({"format": "something else"})");
  EXPECT_THAT(
      refusal(file),
      HasSubstr("field 'format' must be \"pqrl-reinforce-checkpoint-1\", not \"something else\""));
  const fs::path fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(refusal(fifo), HasSubstr("not a regular file"));
}

}  // namespace
