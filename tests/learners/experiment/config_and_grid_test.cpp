// The experiment's config (strict JSON, round trip), grid order, seeds and shards.
#include "pqrl/learners/experiment/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/learners/experiment/runner.hpp"

namespace {

namespace experiment = pqrl::learners::experiment;
using pqrl::learners::agents::EnvKind;

TEST(ExperimentConfig, JsonRoundTripAndDefaults) {
  const auto config = experiment::default_config();
  const auto back = experiment::config_from_json(experiment::to_json(config));
  EXPECT_EQ(experiment::to_json(back).dump(), experiment::to_json(config).dump());
  const auto partial =
      experiment::config_from_json(nlohmann::json::parse(R"({"bits": [8], "sl": {"horizon": 3}})"));
  EXPECT_EQ(partial.bits, (std::vector<long>{8}));
  EXPECT_EQ(partial.sl.horizon, 3);
  EXPECT_EQ(partial.cliffwalk.delta, config.cliffwalk.delta);
}

TEST(ExperimentConfig, RefusesUnknownFieldsAndBadValues) {
  auto refuses = [](const char* text, const char* message) {
    try {
      experiment::config_from_json(nlohmann::json::parse(text));
      ADD_FAILURE() << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(message)) << text;
    }
  };
  refuses(R"({"seed": 1})", "unknown field 'seed'");
  refuses(R"({"quantum": {"vote": 3}})", "unknown field 'quantum.vote'");
  refuses(R"({"bits": "8"})", "field 'bits' has the wrong type");
  refuses(R"({"quantum": {"votes": 2}})", "quantum.votes 2");
  refuses(R"({"cliffwalk": {"gamma": 1.0}})", "cliffwalk.gamma 1 must be < 1");
  refuses(R"({"primes": {"sl": "weak"}})", "primes.sl = 'weak'");
  refuses(R"({"envs": ["sl", "maze"]})", "unknown environment 'maze'");
}

TEST(Grid, CanonicalOrderAndIds) {
  experiment::ExperimentConfig config;
  config.bits = {8, 16};
  config.envs = {EnvKind::sl, EnvKind::deterministic};
  config.agents = {"quantum", "random"};
  config.seeds = 2;
  const auto cells = experiment::grid(config);
  ASSERT_EQ(cells.size(), 16u);
  EXPECT_EQ(cells.front().id(), "b0008-sl-quantum-s00");
  EXPECT_EQ(cells[1].id(), "b0008-sl-quantum-s01");
  EXPECT_EQ(cells[2].id(), "b0008-sl-random-s00");
  EXPECT_EQ(cells.back().id(), "b0016-deterministic-random-s01");
}

TEST(CellSeeds, SharedInstanceAcrossAgentsAndIndependentOfTheGridLists) {
  experiment::ExperimentConfig a;
  const experiment::CellKey quantum{32, EnvKind::cliffwalk, "quantum", 1};
  const experiment::CellKey random{32, EnvKind::cliffwalk, "random", 1};
  const auto sq = experiment::cell_seeds(a, quantum);
  const auto sr = experiment::cell_seeds(a, random);
  EXPECT_EQ(sq.instance, sr.instance);  // the same p, g, s for every agent
  EXPECT_NE(sq.agent, sr.agent);
  EXPECT_NE(sq.learn, sq.eval);
  // Growing the grid changes neither seeds nor the settings hash.
  experiment::ExperimentConfig b = a;
  b.bits.push_back(256);
  b.agents = {"random"};
  b.seeds = 5;
  EXPECT_EQ(experiment::cell_seeds(b, random).agent, sr.agent);
  EXPECT_EQ(experiment::settings_hash(a), experiment::settings_hash(b));
  b.master_seed += 1;
  EXPECT_NE(experiment::cell_seeds(b, random).instance, sr.instance);
  EXPECT_NE(experiment::settings_hash(a), experiment::settings_hash(b));
}

TEST(ParseShard, AcceptsIOfNOnly) {
  EXPECT_EQ(experiment::parse_shard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(experiment::parse_shard("3/4"), std::make_pair(3, 4));
  for (const char* bad : {"4/4", "-1/4", "1", "a/b", "1/0", "1/4x"}) {
    EXPECT_THROW(experiment::parse_shard(bad), std::invalid_argument) << bad;
  }
}

TEST(Fnv1a, PublishedVectors) {
  // FNV-1a 64-bit test vectors (Fowler/Noll/Vo): "" and "a".
  EXPECT_EQ(experiment::fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(experiment::fnv1a("a"), 0xaf63dc4c8601ec8cULL);
}

}  // namespace
