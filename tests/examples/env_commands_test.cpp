// The `pqrl env` commands: list, and replay against the library's own environments.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/envs/registry.hpp"
#include "tests/examples/cli_runner.hpp"

namespace {

using pqrl::testing::run_pqrl;
using ::testing::HasSubstr;

std::vector<nlohmann::json> lines_of(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream stream(out);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

void expect_one_error_line(const pqrl::testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(needle));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(EnvCommands, ListPrintsEveryId) {
  const auto r = run_pqrl("env list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string expected;
  for (const auto& id : pqrl::envs::env_ids()) expected += id + "\n";
  // The DLP environments follow, each with its options and their defaults.
  for (const auto& id : pqrl::envs::dlp_env_ids()) {
    expected += id;
    for (const auto& o : pqrl::envs::dlp_env_options(id))
      expected += " " + o.name + "=" + o.default_value;
    expected += "\n";
  }
  EXPECT_EQ(r.out, expected);
  const auto j = run_pqrl("env list --json");
  ASSERT_EQ(j.exit_code, 0);
  const auto parsed = nlohmann::json::parse(j.out);
  ASSERT_EQ(parsed["envs"].size(), 6u);
  EXPECT_EQ(parsed["envs"][2]["id"], "Acrobot-v1");
  EXPECT_EQ(parsed["envs"][2]["obs_dim"], 6);
  EXPECT_EQ(parsed["envs"][2]["num_actions"], 3);
  EXPECT_EQ(parsed["envs"][1]["max_steps"], 200);
}

TEST(EnvCommands, ReplayPrintsTheLibrarysStepsExactly) {
  const auto r =
      run_pqrl("env replay --env Acrobot-v1 --state=0.05,-0.03,0.02,-0.01 --actions 0,2,1,2,2,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(r.out.rfind("{\"t\":0,\"obs\":[", 0), 0u) << "documented key order";
  auto env = pqrl::envs::make("Acrobot-v1");
  env->set_state(Eigen::Vector4d(0.05, -0.03, 0.02, -0.01));
  const int actions[] = {0, 2, 1, 2, 2, 0};
  for (std::size_t t = 0; t < 6; ++t) {
    const auto step = env->step(actions[t]);
    const auto& line = lines[t];
    EXPECT_EQ(line["t"], t);
    ASSERT_EQ(line["obs"].size(), 6u);
    ASSERT_EQ(line["state"].size(), 4u);
    // Shortest round-trip printing: the parsed doubles are the library's, bit for bit.
    for (int i = 0; i < 6; ++i) EXPECT_EQ(line["obs"][i].get<double>(), step.observation[i]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(line["state"][i].get<double>(), env->state()[i]);
    EXPECT_EQ(line["reward"].get<double>(), step.reward);
    EXPECT_EQ(line["terminated"], step.terminated);
    EXPECT_EQ(line["truncated"], step.truncated);
  }
}

TEST(EnvCommands, ReplayHandDerivedCartPoleStep) {
  // From rest, pushing right: ẋ = 88/451, θ̇ = −12/41 (see tests/envs/cart_pole_test.cpp).
  const auto r = run_pqrl("env replay --env CartPole-v1 --state 0,0,0,0 --actions 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto line = lines_of(r.out).at(0);
  EXPECT_NEAR(line["state"][1].get<double>(), 88.0 / 451.0, 1e-16);
  EXPECT_NEAR(line["state"][3].get<double>(), -12.0 / 41.0, 1e-16);
  EXPECT_EQ(line["obs"][1].get<double>(),
            static_cast<double>(static_cast<float>(line["state"][1].get<double>())));
  EXPECT_EQ(line["reward"], 1.0);
}

TEST(EnvCommands, ReplayStopsAfterTheTerminatingStep) {
  const auto r = run_pqrl("env replay --env CartPole-v1 --state 2.39,1,0,0 --actions 1,1,1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["terminated"], true);
  EXPECT_EQ(lines[0]["reward"], 1.0);
}

TEST(EnvCommands, ReplayTruncatesAtTheTimeLimit) {
  std::string actions = "1";
  for (int i = 1; i < 210; ++i) actions += ",1";
  const auto r = run_pqrl("env replay --env MountainCar-v0 --state=-0.5,0 --actions " + actions);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 200u);
  EXPECT_EQ(lines.back()["truncated"], true);
  EXPECT_EQ(lines.back()["terminated"], false);
  EXPECT_EQ(lines[198]["truncated"], false);
  const auto short_limit =
      run_pqrl("env replay --env MountainCar-v0 --state=-0.5,0 --max-steps 3 --actions " + actions);
  EXPECT_EQ(lines_of(short_limit.out).size(), 3u);
}

TEST(EnvCommands, ReplayHonoursEnvironmentOptions) {
  const auto height =
      run_pqrl("env replay --env MountainCar-v0 --reward height --state=-0.5,0 --actions 1");
  ASSERT_EQ(height.exit_code, 0) << height.err;
  const auto line = lines_of(height.out).at(0);
  const double p = line["state"][0].get<double>();
  EXPECT_NEAR(line["reward"].get<double>(), -1.0 + 0.45 * std::sin(3 * p) + 0.55, 1e-15);
  // Channel t mod 3 is busy at step t: actions 2 and 0 are free, the third action 2
  // collides and, with --max-collisions 1, ends the episode before the fourth action.
  const auto radio = run_pqrl(
      "env replay --env CognitiveRadio --channels 3 --max-collisions 1 --state 0,0 --actions "
      "2,0,2,1");
  ASSERT_EQ(radio.exit_code, 0) << radio.err;
  const auto radio_lines = lines_of(radio.out);
  ASSERT_EQ(radio_lines.size(), 3u);
  EXPECT_EQ(radio_lines[0]["reward"], 1.0);
  EXPECT_EQ(radio_lines[1]["reward"], 1.0);
  EXPECT_EQ(radio_lines[2]["reward"], -1.0);
  EXPECT_EQ(radio_lines[2]["terminated"], true);
  EXPECT_EQ(radio_lines[2]["obs"].size(), 3u);
}

TEST(EnvCommands, BadInputIsExitTwoWithOneLineNamingTheValue) {
  expect_one_error_line(run_pqrl("env replay --env CartPole-v1 --state 0,0,0,0 --actions 1,2"),
                        "action 2");
  expect_one_error_line(run_pqrl("env replay --env CartPole-v1 --state 0,0,q,0 --actions 1"),
                        "'q'");
  expect_one_error_line(run_pqrl("env replay --env CartPole-v1 --state 0,0 --actions 1"),
                        "2 components, expected 4");
  expect_one_error_line(run_pqrl("env replay --env Pong-v5 --state 0 --actions 1"), "'Pong-v5'");
  expect_one_error_line(
      run_pqrl("env replay --env MountainCar-v0 --reward tall --state 0,0 --actions 1"), "'tall'");
  expect_one_error_line(run_pqrl("env replay --env CartPole-v1 --actions 1"), "--state");
  expect_one_error_line(run_pqrl("env replay --env SL-PQC --margin 0.6 --seed 1 --actions 1"),
                        "margin 0.6");
}

TEST(EnvCommands, ListShowsTheDlpEnvironmentsWithTheirOptions) {
  const auto r = run_pqrl("env list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\nSL-DLP-v0 bits=32 prime=safe seed=0 gamma=1 horizon=1\n"));
  EXPECT_THAT(r.out,
              HasSubstr("\nCliffwalk-DLP-v0 bits=32 prime=smooth seed=0 delta=0.86 gamma=0.9\n"));
  EXPECT_THAT(r.out, HasSubstr("\nDeterministic-DLP-v0 bits=32 prime=safe seed=0 gamma=1 k=64\n"));
  const auto j = run_pqrl("env list --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto dlp = nlohmann::json::parse(j.out)["dlp_envs"];
  ASSERT_EQ(dlp.size(), 3u);
  EXPECT_EQ(dlp[1]["id"], "Cliffwalk-DLP-v0");
  EXPECT_EQ(dlp[1]["kind"], "cliffwalk");
  EXPECT_EQ(dlp[1]["num_actions"], 2);
  EXPECT_EQ(dlp[1]["options"]["delta"], 0.86);
  EXPECT_EQ(dlp[1]["options"]["prime"], "smooth");
  EXPECT_EQ(dlp[2]["options"]["k"], 64);
}

TEST(EnvCommands, ReplaySteppsADlpEnvironmentFromItsReset) {
  const auto r =
      run_pqrl("env replay --env SL-DLP-v0 --bits 32 --seed 1 --horizon 3 --actions 1,0,1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(r.out.rfind("{\"t\":0,\"x\":\"", 0), 0u) << "the reset first, x in decimal";
  EXPECT_FALSE(lines[0].contains("reward"));
  pqrl::envs::EnvOptions options;
  options.bits = 32;
  options.instance_seed = 1;
  options.horizon = 3;
  auto env = pqrl::envs::make_dlp("SL-DLP-v0", options);
  EXPECT_EQ(lines[0]["x"], pqrl::dlp::to_string(env->reset(1).x));
  const int actions[] = {1, 0, 1};
  for (std::size_t t = 1; t <= 3; ++t) {
    const auto step = env->step(actions[t - 1]);
    EXPECT_EQ(lines[t]["t"], t);
    EXPECT_EQ(lines[t]["x"], pqrl::dlp::to_string(step.observation.x));
    EXPECT_FALSE(lines[t].contains("label"));  // SL-DLP shows no label
    EXPECT_EQ(lines[t]["reward"].get<double>(), step.reward);
    EXPECT_EQ(lines[t]["terminated"], step.terminated);
    EXPECT_EQ(lines[t]["truncated"], step.truncated);
  }
  EXPECT_EQ(lines[3]["terminated"], true);
  // The default horizon 1 ends the episode at the first action.
  const auto one = run_pqrl("env replay --env SL-DLP-v0 --bits 32 --seed 1 --actions 1,0,1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(lines_of(one.out).size(), 2u);
}

TEST(EnvCommands, ReplayShowsDeterministicDlpsLabelsWhereShown) {
  const auto r = run_pqrl(
      "env replay --env Deterministic-DLP-v0 --bits 16 --k 2 --seed 4 --actions 0,0,0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);              // the reset, then k + 1 = 3 steps ending the episode
  EXPECT_TRUE(lines[0].contains("label"));  // training states x_0, x_1 show their label
  EXPECT_TRUE(lines[1].contains("label"));
  EXPECT_FALSE(lines[2].contains("label"));  // the test state x_k does not
  EXPECT_EQ(lines[3]["truncated"], true);
  EXPECT_EQ(lines[3]["terminated"], false);
  const double reward = lines[3]["reward"].get<double>();
  EXPECT_TRUE(reward == 1.0 ? lines[3]["x"] == lines[0]["x"] : lines[3]["x"] == "0")
      << "a right label returns to x_0, a wrong one leads to limbo (x = 0)";
}

TEST(EnvCommands, BadDlpReplayInputIsExitTwo) {
  expect_one_error_line(run_pqrl("env replay --env SL-DLP-v0 --state 1 --actions 0"), "--seed");
  expect_one_error_line(run_pqrl("env replay --env SL-DLP-v0 --bits 16 --actions 0,2"), "action 2");
  expect_one_error_line(run_pqrl("env replay --env SL-DLP-v0 --bits 16 --prime strong --actions 0"),
                        "'strong'");
  expect_one_error_line(run_pqrl("env replay --env Cliffwalk-DLP-v0 --delta 2 --actions 0"),
                        "delta 2");
}

}  // namespace
