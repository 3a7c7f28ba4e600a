// Config and cell files as a person (or a disk) may get them wrong: numbers never narrowed,
// files read with size and depth limits, a tampered cell never reaches results.json.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/learners/experiment/config.hpp"
#include "pqrl/learners/experiment/factory.hpp"
#include "pqrl/learners/experiment/runner.hpp"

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
namespace experiment = pqrl::learners::experiment;
using ::testing::HasSubstr;
using ::testing::Not;

std::string refusal(const char* text) {
  try {
    (void)experiment::config_from_json(nlohmann::json::parse(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << text;
  return {};
}

void expect_plain(const std::string& message) {
  EXPECT_THAT(message, Not(HasSubstr("::"))) << message;
  EXPECT_THAT(message, Not(HasSubstr("json.exception"))) << message;
}

TEST(ConfigReading, NumbersAreNeverNarrowed) {
  // Before: votes 4294967297 was read as 1, master_seed 1e30 as 0, train_steps -1 as 2^64-1.
  const std::string votes = refusal(R"({"quantum": {"votes": 4294967297}})");
  EXPECT_THAT(votes, HasSubstr("config: field 'quantum.votes' is not an integer"));
  expect_plain(votes);
  const std::string seed = refusal(R"({"master_seed": 1e30})");
  EXPECT_THAT(seed, HasSubstr("config: field 'master_seed' is not an integer"));
  expect_plain(seed);
  const std::string steps = refusal(R"({"sl": {"train_steps": -1}})");
  EXPECT_THAT(steps, HasSubstr("config: field 'sl.train_steps' is not an integer"));
  expect_plain(steps);
  EXPECT_THAT(refusal(R"({"seeds": 2.5})"), HasSubstr("field 'seeds' is not an integer"));
  EXPECT_THAT(refusal(R"({"bits": [8, 16.5]})"),
              HasSubstr("field 'bits[1]' is not an integer in [-9223372036854775808, "
                        "9223372036854775807]: 16.5"));
  EXPECT_THAT(refusal(R"({"dnn": {"hidden": [16, -1e10]}})"), HasSubstr("field 'dnn.hidden[1]'"));
  EXPECT_THAT(refusal(R"({"primes": {"sl": 1}})"),
              HasSubstr("field 'primes.sl' has the wrong type: expected a string, not 1"));
  EXPECT_THAT(refusal(R"({"sl": 3})"),
              HasSubstr("field 'sl' has the wrong type: expected an object"));
  EXPECT_THAT(refusal(R"([1])"), HasSubstr("config: expected a JSON object"));
  // Integral floats are integers: 1e3 episodes is 1000 episodes.
  const auto c =
      experiment::config_from_json(nlohmann::json::parse(R"({"sl": {"eval_episodes": 1e3}})"));
  EXPECT_EQ(c.sl.eval_episodes, 1000u);
}

struct ConfigFiles : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("pqrl_config_reading_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    pqrl::write_file_atomically(dir / name, text);
    return dir / name;
  }
  static std::string refusal(const fs::path& file) {
    try {
      (void)experiment::read_config_file(file);
    } catch (const std::exception& e) {
      return e.what();
    }
    ADD_FAILURE() << file;
    return {};
  }
};

TEST_F(ConfigFiles, MessagesNameTheFileAndDeepOrSpecialFilesAreRefused) {
  const auto good = write("good.json", R"({"bits": [8], "seeds": 1})");
  EXPECT_EQ(experiment::read_config_file(good).bits, (std::vector<long>{8}));
  const auto typo = write("typo.json", R"({"sl": {"gama": 0.5}})");
  EXPECT_EQ(refusal(typo), "config '" + typo.string() + "': unknown field 'sl.gama'");
  const auto bad = write("bad.json", R"({"bits": [4]})");
  EXPECT_EQ(refusal(bad), "config '" + bad.string() + "': bits 4 outside [8, 4096]");
  const auto deep = write("deep.json", deep_json("{\"bits\": ", 100000, "}"));
  EXPECT_THAT(refusal(deep), HasSubstr("deeper than the limit"));
  const auto text = write("text.json", "bits: 8");
  const std::string m = refusal(text);
  EXPECT_THAT(
      m, HasSubstr("config '" + text.string() + "' is not valid JSON: invalid literal at line 1"));
  expect_plain(m);
  const fs::path fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(refusal(fifo), HasSubstr("not a regular file"));
}

// A one-cell experiment (8 bits, SL-DLP, the random agent): cheap to run for real.
experiment::ExperimentConfig one_cell() {
  experiment::ExperimentConfig config;
  config.bits = {8};
  config.envs = {pqrl::learners::agents::EnvKind::sl};
  config.agents = {"random"};
  config.seeds = 1;
  config.sl.eval_episodes = 20;
  return config;
}

TEST_F(ConfigFiles, TamperedCellsAreNeverUsedAndResultsStaySmall) {
  const auto config = one_cell();
  experiment::RunOptions options;
  options.out = dir / "run";
  const auto factory = experiment::default_instance_factory();
  auto summary = experiment::run_experiment(config, factory, options);
  ASSERT_EQ(summary.ran, 1u);
  const fs::path cell = options.out / "cells" / "b0008-sl-random-s00.json";
  // Cells are identical across runs except their timing.
  const auto untimed = [&] {
    auto j = nlohmann::json::parse(pqrl::read_file(cell));
    j.erase("timing");
    return j.dump();
  };
  const std::string original = pqrl::read_file(cell);
  const std::string original_untimed = untimed();
  // A real cell is read back and reused.
  summary = experiment::run_experiment(config, factory, options);
  EXPECT_EQ(summary.reused, 1u);
  EXPECT_EQ(summary.ran, 0u);
  const auto hash = experiment::settings_hash(config);
  const auto tampered = [&](const std::string& text) {
    pqrl::write_file_atomically(cell, text);
    const auto s = experiment::run_experiment(config, factory, options);
    EXPECT_EQ(s.reused, 0u) << text.substr(0, 200);
    EXPECT_EQ(s.ran, 1u);
    EXPECT_EQ(untimed(), original_untimed) << "the cell is run again and replaced";
    EXPECT_LT(fs::file_size(options.out / "results.json"), 100000u);
  };
  // The issue's SIGSEGV: a cell with an array nested 100,000 deep (and the matching hash).
  tampered(deep_json("{\"settings_hash\": \"" + hash + "\", \"agent\": ", 100000, "}"));
  // 30,000 levels made a 300 KB cell a 900 MB results.json.
  tampered(deep_json("{\"settings_hash\": \"" + hash + "\", \"agent\": {\"x\": ", 30000, "}}"));
  // Right hash, wrong shapes: each would have thrown nlohmann's text or crashed the tables.
  nlohmann::json j = nlohmann::json::parse(original);
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json t = j;
    edit(t);
    return t.dump();
  };
  tampered(with([](nlohmann::json& t) { t["result"]["value"]["mean"] = "high"; }));
  tampered(with([](nlohmann::json& t) { t["key"]["bits"] = 4294967304.0; }));
  tampered(with([](nlohmann::json& t) { t["key"]["agent"] = "quantum"; }));
  tampered(with([](nlohmann::json& t) { t.erase("timing"); }));
  tampered(with([](nlohmann::json& t) { t["result"]["checks"] = 7; }));
  tampered(with([](nlohmann::json& t) { t["extra"] = 1; }));
}

}  // namespace
