// The `pqrl pqc` contract: eval (exact and shots), info, preset, presets; errors
// end with exit code 2 and one line on stderr.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "tests/examples/cli_runner.hpp"
#include "tests/quantum/qasm_reader.hpp"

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

// pqc export: the file, read back by the independent reader of tests/quantum, gives the
// library's state for the same model, parameters and input.
std::vector<std::complex<double>> library_state(const pol::PqcModel& model,
                                                const Eigen::VectorXd& params,
                                                const std::vector<double>& input) {
  pqrl::quantum::Simulator sim(pol::build_circuit(model));
  const auto circuit_params = params.head(pol::layout_of(model).circuit_size);
  sim.bind_parameters({circuit_params.data(), static_cast<std::size_t>(circuit_params.size())});
  sim.bind_input(input);
  sim.run();
  const auto& a = sim.state().amplitudes();
  return {a.data(), a.data() + a.size()};
}

double max_distance(const std::vector<std::complex<double>>& a,
                    const std::vector<std::complex<double>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(PqcExport, BoundFilesReadBackToTheLibrarysState) {
  const std::vector<double> input{0.1, -0.2, 0.3, 0.4};
  const auto model = pol::preset_model("cartpole-softmax", 0, 0);
  pqrl::Rng init(0);
  const Eigen::VectorXd params = pol::initial_parameters(model, init);
  for (const std::string format : {"qasm2", "qasm3"}) {
    const auto r = run_pqrl(
        "pqc export --preset cartpole-softmax --input 0.1,-0.2,0.3,0.4 --format " + format);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    pqrl::testing::QasmReader reader;
    EXPECT_LT(max_distance(reader.run(r.out), library_state(model, params, input)), 1e-12);
    EXPECT_THAT(r.out, HasSubstr("preset cartpole-softmax"));
  }
  // A params file and --out: the same state for other parameters.
  pqrl::Rng other(99);
  const Eigen::VectorXd p2 = pol::initial_parameters(model, other);
  const auto params_file =
      temp_file("export_params.json", pol::parameters_to_json(model, p2).dump());
  const auto out =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_export.qasm");
  const auto w =
      run_pqrl("pqc export --preset cartpole-softmax --input 0.1,-0.2,0.3,0.4 --params " +
               params_file + " --out " + out.string());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_TRUE(w.out.empty());
  pqrl::testing::QasmReader reader;
  EXPECT_LT(max_distance(reader.run(pqrl::testing::slurp(out)), library_state(model, p2, input)),
            1e-12);
  std::filesystem::remove(out);
  std::filesystem::remove(params_file);
}

TEST(PqcExport, UnboundQasm3NamesTheParameterGroups) {
  const auto model = pol::preset_model("acrobot-raw", 2, 0);
  const auto r = run_pqrl("pqc export --preset acrobot-raw --depth 2 --unbound");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("input float[64] phi_0;"));
  EXPECT_THAT(r.out, HasSubstr("input float[64] lambda_0;"));
  EXPECT_THAT(r.out, HasSubstr("input float[64] s_0;"));
  // Bound by name to seeded parameters and an input: the library's state.
  const auto l = pol::layout_of(model);
  pqrl::Rng init(5);
  const Eigen::VectorXd params = pol::initial_parameters(model, init);
  std::vector<double> input;
  pqrl::testing::QasmReader reader;
  for (int q = 0; q < model.qubits; ++q) {
    input.push_back(0.1 * (q + 1));
    reader.bindings[fmt::format("s_{}", q)] = input.back();
  }
  for (Eigen::Index k = 0; k < l.circuit_size; ++k) {
    std::string name = k < l.theta_offset    ? fmt::format("phi_{}", k - l.phi_offset)
                       : k < l.lambda_offset ? fmt::format("theta_{}", k - l.theta_offset)
                                             : fmt::format("lambda_{}", k - l.lambda_offset);
    reader.bindings[name] = params[k];
  }
  EXPECT_LT(max_distance(reader.run(r.out), library_state(model, params, input)), 1e-12);
}

TEST(PqcExport, BadOptionsAreExitTwoWithOneLine) {
  expect_usage_error("pqc export --preset cartpole-softmax --input 0,0,0,0 --format qasm4",
                     "--format: unknown circuit format 'qasm4'");
  expect_usage_error("pqc export --preset cartpole-softmax --unbound --format qasm2",
                     "--unbound needs --format qasm3");
  expect_usage_error("pqc export --preset cartpole-softmax --unbound --input 0,0,0,0",
                     "--unbound takes no --params or --input");
  expect_usage_error("pqc export --preset cartpole-softmax", "give --input");
  expect_usage_error("pqc export --preset cartpole-softmax --input 0,0", "2 values");
  expect_usage_error("pqc export --preset cartpole-softmax --input 0,nan,0,0", "input[1] = nan");
}

}  // namespace
