// The `pqrl pqc` contract: eval (exact and shots), info, preset, presets; errors
// end with exit code 2 and one line on stderr.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "tests/examples/cli_runner.hpp"

namespace {

using pqrl::testing::run_pqrl;
using ::testing::HasSubstr;
namespace pol = pqrl::learners::policies;

nlohmann::json run_json(const std::string& args) {
  const auto r = run_pqrl(args);
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return nlohmann::json::parse(r.out);
}

std::string temp_file(const std::string& name, const std::string& contents) {
  const auto path =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << contents;
  return path.string();
}

void expect_usage_error(const std::string& args, const std::string& message) {
  const auto r = run_pqrl(args);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(message)) << args;
}

TEST(PqcEval, DefaultsMatchTheLibraryWithSeedZero) {
  const auto j =
      run_json("pqc eval --preset cartpole-softmax --input 0.1,-0.2,0.3,0.05 --action 1 --json");
  EXPECT_EQ(j["num_params"], 119);
  EXPECT_EQ(j["grad_log_prob"]["phi"].size(), 48u);
  EXPECT_EQ(j["grad_log_prob"]["theta"].size(), 30u);
  EXPECT_EQ(j["grad_log_prob"]["lambda"].size(), 40u);
  EXPECT_EQ(j["grad_log_prob"]["w"].size(), 1u);
  const pol::PqcModel m = pol::preset_model("cartpole-softmax");
  pqrl::Rng init(0);
  auto policy = pol::make_pqc_policy(m, pol::initial_parameters(m, init));
  const Eigen::VectorXd s = (Eigen::VectorXd(4) << 0.1, -0.2, 0.3, 0.05).finished();
  Eigen::VectorXd probs, g;
  policy->probabilities(s, probs);
  policy->grad_log_prob(s, 1, g);
  EXPECT_EQ(j["probabilities"][1].get<double>(), probs[1]);  // shortest round-trip doubles
  EXPECT_EQ(j["grad_log_prob"]["theta"][7].get<double>(), g[48 + 7]);
  EXPECT_EQ(j["grad_log_prob"]["w"][0].get<double>(), g[118]);
}

TEST(PqcEval, HandDerivedStateFromAParamsFile) {
  // φ = 0 except Ry(-π/2) on every qubit in layer 0, θ = 0, λ = 0: H then Ry(-π/2) sends
  // |0> to |0>, so <Z0Z1Z2Z3> = 1, <O> = (w, -w) and π(0) = e^{2w}/(e^{2w} + 1).
  const pol::PqcModel m = pol::preset_model("cartpole-softmax", 1);
  std::vector<double> phi(16, 0.0);
  for (int q = 0; q < 4; ++q) phi[static_cast<std::size_t>(q * 2)] = -std::numbers::pi / 2;
  const nlohmann::json params{{"phi", phi},
                              {"theta", std::vector<double>(6, 0.0)},
                              {"lambda", std::vector<double>(8, 0.0)},
                              {"w", {0.75}}};
  const auto file = temp_file("params.json", params.dump());
  const auto j = run_json("pqc eval --preset cartpole-softmax --depth 1 --params " + file +
                          " --input 1,2,3,4 --json");
  EXPECT_NEAR(j["expectations"][0].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(j["expectations"][1].get<double>(), -0.75, 1e-12);
  EXPECT_NEAR(j["probabilities"][0].get<double>(), std::exp(1.5) / (std::exp(1.5) + 1.0), 1e-12);
  // ∂log π(0)/∂w = 2βπ(1)<Z…Z> (the weight enters both logits with opposite signs).
  EXPECT_NEAR(j["grad_log_prob"]["w"][0].get<double>(), 2.0 / (std::exp(1.5) + 1.0), 1e-12);
  const auto beta = run_json("pqc eval --preset cartpole-softmax --depth 1 --params " + file +
                             " --input 1,2,3,4 --beta 2 --json");
  EXPECT_NEAR(beta["probabilities"][0].get<double>(), std::exp(3.0) / (std::exp(3.0) + 1.0), 1e-12);
  std::filesystem::remove(file);
}

TEST(PqcEval, ShotsAreSeeded) {
  const std::string base =
      "pqc eval --preset mountaincar-raw --depth 4 --input 0.3,-0.1 --action 2 --shots 64 --json";
  const auto a = run_pqrl(base + " --seed 9"), b = run_pqrl(base + " --seed 9"),
             c = run_pqrl(base + " --seed 10");
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["shots"], 64);
  for (const auto& p : j["probabilities"]) {
    const double scaled = p.get<double>() * 64;
    EXPECT_NEAR(scaled, std::round(scaled), 1e-9);  // frequencies of 64 shots
  }
}

TEST(PqcEval, PresetJsonAsModelFileGivesTheSameResult) {
  const auto preset = run_pqrl("pqc preset acrobot-raw --depth 2");
  ASSERT_EQ(preset.exit_code, 0);
  const auto file = temp_file("model.json", preset.out);
  const std::string tail = " --input 0.1,0.2,0.3,0.4,0.5,0.6 --json";
  EXPECT_EQ(run_pqrl("pqc eval --model " + file + tail).out,
            run_pqrl("pqc eval --preset acrobot-raw --depth 2" + tail).out);
  std::filesystem::remove(file);
}

TEST(PqcEval, PlainOutputIsTheProbabilitiesOnOneLine) {
  const auto r = run_pqrl("pqc eval --preset cognitive-radio-softmax --qubits 3 --input 0,1,0");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), ','), 2);
}

TEST(PqcInfo, ListsGatesInOrderAndCounts) {
  const auto j = run_json("pqc info --preset cartpole-softmax --json");
  EXPECT_EQ(j["num_params"], 119);
  EXPECT_EQ(j["groups"]["theta"], 30);
  EXPECT_EQ(j["num_gates"], 4 + 5 * 22 + 8);
  EXPECT_EQ(j["gates"][0], "h q0");
  EXPECT_EQ(j["gates"][4], "ry q0 phi[0]");
  EXPECT_EQ(j["gates"][12], "rzz q0 q1 theta[0]");
  EXPECT_EQ(j["gates"][18], "ry q0 lambda[0]*s[0]");
  const auto mc = run_json("pqc info --preset mountaincar-raw --depth 4 --json");
  EXPECT_EQ(mc["num_params"], 36);
  EXPECT_EQ(mc["gates"][6], "cz q0 q1");
  const auto plain = run_pqrl("pqc info --preset sl-pqc-softmax");
  EXPECT_THAT(plain.out, HasSubstr("parameters 37: phi 20 lambda 16 w 1"));
}

TEST(PqcPreset, PrintsEveryPresetAsALoadableModel) {
  const auto list = run_pqrl("pqc presets");
  ASSERT_EQ(list.exit_code, 0);
  EXPECT_THAT(list.out, HasSubstr("cliffwalk-pqc-softmax\n"));
  for (const auto& name : pol::preset_names()) {
    const auto j = run_json("pqc preset " + name);
    EXPECT_EQ(pol::model_from_json(j), pol::preset_model(name)) << name;
  }
  const auto info = run_json("pqc presets --json");
  EXPECT_EQ(info["presets"][0]["paper_depths"], nlohmann::json::parse("[1, 5]"));
}

TEST(PqcHelp, GroupIsListedAndNeedsASubcommand) {
  const auto help = run_pqrl("--help");
  EXPECT_THAT(help.out, HasSubstr("pqc"));
  const auto pqc_help = run_pqrl("pqc --help");
  EXPECT_EQ(pqc_help.exit_code, 0);
  for (const char* sub : {"eval", "info", "preset", "presets"})
    EXPECT_THAT(pqc_help.out, HasSubstr(sub));
  EXPECT_EQ(run_pqrl("pqc").exit_code, 2);
}

TEST(PqcErrors, BadInputIsExitTwoWithOneLine) {
  expect_usage_error("pqc eval --preset pendulum --input 1", "unknown preset 'pendulum'");
  expect_usage_error("pqc eval --preset cartpole-softmax --input 1,2,3",
                     "--input: 3 values, the model has 4 qubits");
  expect_usage_error("pqc eval --preset cartpole-softmax --input 1,2,x,4", "'x' is not a number");
  expect_usage_error("pqc eval --preset cartpole-softmax --input 1,2,3,4 --action 2",
                     "--action: 2 outside [0, 2)");
  expect_usage_error("pqc eval --preset cartpole-raw --input 1,2,3,4 --beta 2",
                     "--beta applies to softmax");
  expect_usage_error("pqc eval --input 1,2,3,4", "exactly one of --preset NAME, --model FILE");
  expect_usage_error("pqc eval --model /nonexistent/model.json --input 1",
                     "cannot read '/nonexistent/model.json'");
  expect_usage_error("pqc eval --preset cartpole-softmax --depth -2 --input 1,2,3,4", "depth -2");
  expect_usage_error("pqc preset cognitive-radio-softmax --qubits 7", "does not take 7 qubits");
  const auto bad = temp_file("bad.json", R"({"phi": [1, 2]})");
  expect_usage_error("pqc eval --preset cartpole-softmax --params " + bad + " --input 1,2,3,4",
                     "group 'phi' has 2 values, the model needs 48");
  std::filesystem::remove(bad);
}

}  // namespace
