// CellResult: run_cell's result as a value, written and read in one place. A cell's JSON
// round-trips byte for byte (what keeps results.json identical on resume and merge), and
// reading refuses unknown, missing or mistyped fields naming them.
#include "pqrl/learners/experiment/cell_result.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pqrl/learners/experiment/factory.hpp"
#include "pqrl/learners/experiment/runner.hpp"

namespace {

namespace experiment = pqrl::learners::experiment;
using nlohmann::json;
using pqrl::learners::agents::EnvKind;
using ::testing::HasSubstr;

experiment::ExperimentConfig small_config() {
  experiment::ExperimentConfig config;
  config.bits = {8};
  config.envs = {EnvKind::sl, EnvKind::cliffwalk, EnvKind::deterministic};
  config.agents = {"quantum", "random"};
  config.seeds = 1;
  config.sl.eval_episodes = 20;
  config.cliffwalk.eval_episodes = 10;
  config.deterministic.instances = 3;
  config.quantum.max_train_size = 100;
  return config;
}

TEST(CellResult, EveryEnvironmentsCellRoundTripsByteForByte) {
  const auto config = small_config();
  const auto factory = experiment::default_instance_factory();
  for (const auto& key : experiment::grid(config)) {
    const auto cell = experiment::run_cell(config, key, factory, "test");
    const std::string text = experiment::to_json(cell).dump(2);
    const auto back = experiment::cell_result_from_json(json::parse(text), "cell");
    EXPECT_EQ(experiment::to_json(back).dump(2), text) << key.id();
    EXPECT_EQ(back.key, key);
    EXPECT_EQ(back.seeds, experiment::cell_seeds(config, key));
    EXPECT_EQ(back.master_seed, config.master_seed);
    EXPECT_EQ(back.settings_hash, experiment::settings_hash(config));
    // The fields the tables read are there for each environment.
    const json j = json::parse(text);
    EXPECT_EQ(j.at("id"), key.id());
    if (key.env != EnvKind::cliffwalk) {
      EXPECT_TRUE(j.at("result").contains("accuracy")) << key.id();
    }
    EXPECT_EQ(j.at("result").contains("fraction_value_one"), key.env == EnvKind::deterministic);
    if (key.agent == "quantum") {
      EXPECT_FALSE(back.result.checks.empty()) << key.id();
    }
  }
}

TEST(CellResult, NonFiniteNumbersAreWrittenAsNullAndReadBack) {
  experiment::CellResult cell;
  cell.key = {16, EnvKind::cliffwalk, "random", 2};
  cell.result.value = {0.5, 0.1, std::numeric_limits<double>::quiet_NaN(), 0.6, 10};
  cell.result.exact_value = std::numeric_limits<double>::infinity();
  cell.result.checks.push_back(
      {"eq12", "V >= 0", 0.0, true, std::numeric_limits<double>::quiet_NaN(), false});
  const json j = json::parse(experiment::to_json(cell).dump());
  EXPECT_TRUE(j.at("result").at("value").at("low").is_null());
  EXPECT_TRUE(j.at("result").at("exact_value").is_null());
  EXPECT_FALSE(j.at("result").contains("accuracy"));
  const auto back = experiment::cell_result_from_json(j, "cell");
  EXPECT_TRUE(std::isnan(back.result.value.low));
  ASSERT_TRUE(back.result.exact_value.has_value());
  EXPECT_TRUE(std::isnan(*back.result.exact_value));
  EXPECT_EQ(experiment::to_json(back).dump(), j.dump());
}

TEST(CellResult, ReadingRefusesWhatToJsonDoesNotWrite) {
  experiment::CellResult cell;
  cell.key = {8, EnvKind::sl, "tabular", 0};
  const json good = experiment::to_json(cell);
  auto refusal = [&](auto&& edit) {
    json j = good;
    edit(j);
    try {
      experiment::cell_result_from_json(j, "cell 'x.json'");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refusal([](json& j) { j["extra"] = 1; }), HasSubstr("unknown field 'extra'"));
  EXPECT_THAT(refusal([](json& j) { j["result"].erase("v_opt"); }),
              HasSubstr("missing field 'result.v_opt'"));
  EXPECT_THAT(refusal([](json& j) { j["key"]["bits"] = 8192; }), HasSubstr("'key.bits'"));
  EXPECT_THAT(refusal([](json& j) { j["seeds"]["agent"] = -1; }), HasSubstr("'seeds.agent'"));
  EXPECT_THAT(refusal([](json& j) { j["id"] = "b0008-sl-random-s00"; }),
              HasSubstr("does not match its key (b0008-sl-tabular-s00)"));
  EXPECT_THAT(refusal([](json& j) {
                j["result"]["checks"] = {{{"name", "x"}}};
              }),
              HasSubstr("result.checks[0]"));
  EXPECT_THAT(refusal([](json& j) { j["key"]["env"] = "maze"; }), HasSubstr("'maze'"));
  EXPECT_EQ(refusal([](json&) {}), "accepted");
  EXPECT_THAT(refusal([](json& j) { j["extra"] = 1; }), ::testing::StartsWith("cell 'x.json': "));
}

}  // namespace
