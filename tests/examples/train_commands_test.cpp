#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "pqrl/core/atomic_file.hpp"
#include "tests/examples/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using pqrl::testing::run_pqrl;
using pqrl::testing::slurp;
using ::testing::HasSubstr;

// A scratch folder for one test, removed at its end.
struct Scratch : pqrl::testing::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("pqrl_train_test_" + name) {}
};

struct CsvRow {
  std::vector<std::string> cells;
};

std::vector<CsvRow> read_csv(const std::string& path) {
  std::vector<CsvRow> rows;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line)) {
    CsvRow row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.cells.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

/// curve.csv without its wall-clock column (the one thing a resumed run may change).
std::string curve_without_wall(const std::string& path) {
  std::string out;
  for (const auto& row : read_csv(path)) {
    for (std::size_t k = 0; k + 1 < row.cells.size(); ++k) out += row.cells[k] + ",";
    out += "\n";
  }
  return out;
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

std::string fmt_hex8(std::uint64_t x) {
  char text[17];
  std::snprintf(text, sizeof text, "%08llx", static_cast<unsigned long long>(x));
  return text;
}

TEST(TrainCommand, WritesCurveParamsAndProgress) {
  Scratch s("outputs");
  const auto r = run_pqrl(
      "train --env CartPole-v1 --model softmax --episodes 30 --seed 4 --json --out " + s / "run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary.at("episodes"), 30);
  EXPECT_EQ(summary.at("num_parameters"), 119);
  // Progress line on stderr: episode, mean of the last 10, episodes/s, ETA.
  EXPECT_THAT(r.err, HasSubstr("episode 30/30  mean(last 10) "));
  EXPECT_THAT(r.err, HasSubstr(" episodes/s  ETA "));

  const auto rows = read_csv(s / "run/curve.csv");
  ASSERT_EQ(rows.size(), 31u);
  EXPECT_EQ(rows[0].cells, (std::vector<std::string>{"episode", "return", "length", "mean_last_10",
                                                     "beta", "wall_seconds"}));
  double window = 0.0;
  for (std::size_t k = 1; k <= 30; ++k) {
    ASSERT_EQ(rows[k].cells.size(), 6u);
    EXPECT_EQ(std::stol(rows[k].cells[0]), static_cast<long>(k));
    // CartPole pays 1 per step: the return equals the length, at most 500.
    EXPECT_EQ(std::stod(rows[k].cells[1]), std::stod(rows[k].cells[2]));
    EXPECT_LE(std::stod(rows[k].cells[2]), 500.0);
    window += std::stod(rows[k].cells[1]);
    if (k > 10) window -= std::stod(rows[k - 10].cells[1]);
    EXPECT_NEAR(std::stod(rows[k].cells[3]),
                window / static_cast<double>(std::min<std::size_t>(k, 10)), 1e-9);
    EXPECT_EQ(rows[k].cells[4], "1");  // CartPole's final β is 1
  }
  EXPECT_EQ(summary.at("final_mean_last_10").get<double>(), std::stod(rows[30].cells[3]));

  // params.json: the PQC issue's four groups, sized as the depth-5 CartPole ansatz.
  const auto params = read_json(s / "run/params.json");
  EXPECT_EQ(params.at("phi").size(), 48u);     // (D+1)·n·2
  EXPECT_EQ(params.at("theta").size(), 30u);   // D·6 pairs
  EXPECT_EQ(params.at("lambda").size(), 40u);  // D·n·2
  EXPECT_EQ(params.at("w").size(), 1u);
  EXPECT_TRUE(fs::exists(s / "run/run.json"));
  EXPECT_EQ(read_json(s / "run/checkpoint.json").at("episodes_done"), 30);
}

TEST(TrainCommand, ResumeAfterKillEqualsTheUninterruptedRun) {
  Scratch s("resume");
  // 60 batches: long enough (about a second) that a kill right after the first
  // checkpoint lands mid-run.
  const std::string common =
      "train --env CartPole-v1 --model softmax --episodes 600 --seed 9 --checkpoint-every 1 "
      "--quiet";
  ASSERT_EQ(run_pqrl(common + " --out " + s / "whole").exit_code, 0);

  // A real SIGKILL as soon as the first checkpoint is on disk.
  const pid_t pid = pqrl::testing::spawn_pqrl(common + " --out " + s / "killed");
  ASSERT_GT(pid, 0);
  while (!fs::exists(s / "killed/checkpoint.json")) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "pqrl ended before its first checkpoint";
    ::usleep(200);
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const int status = pqrl::testing::wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run finished first";
  EXPECT_FALSE(fs::exists(s / "killed/params.json"));
  const long batches = read_json(s / "killed/checkpoint.json").at("batches_done").get<long>();
  EXPECT_GE(batches, 1);
  EXPECT_LT(batches, 60);

  const auto resumed = run_pqrl("train --quiet --threads 2 --resume " + s / "killed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(curve_without_wall(s / "killed/curve.csv"), curve_without_wall(s / "whole/curve.csv"));
  EXPECT_EQ(slurp(s / "killed/params.json"), slurp(s / "whole/params.json"));
  EXPECT_EQ(read_csv(s / "whole/curve.csv").size(), 601u);

  // Resuming a finished run trains nothing and rewrites the same results.
  const std::string params = slurp(s / "whole/params.json");
  const auto again = run_pqrl("train --quiet --resume " + s / "whole");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(slurp(s / "whole/params.json"), params);
  EXPECT_EQ(read_csv(s / "whole/curve.csv").size(), 601u);
}

TEST(TrainCommand, SameSeedSameCurveForAnyThreadCount) {
  Scratch s("seeds");
  const std::string common =
      "train --env CognitiveRadio --qubits 3 --model softmax --episodes 20 --quiet";
  ASSERT_EQ(run_pqrl(common + " --seed 5 --out " + s / "a").exit_code, 0);
  ASSERT_EQ(run_pqrl(common + " --seed 5 --threads 2 --batch-size 4 --out " + s / "b").exit_code,
            0);
  ASSERT_EQ(run_pqrl(common + " --seed 5 --batch-size 4 --out " + s / "c").exit_code, 0);
  ASSERT_EQ(run_pqrl(common + " --seed 6 --out " + s / "d").exit_code, 0);
  EXPECT_EQ(curve_without_wall(s / "b/curve.csv"), curve_without_wall(s / "c/curve.csv"));
  EXPECT_EQ(slurp(s / "b/params.json"), slurp(s / "c/params.json"));
  EXPECT_NE(slurp(s / "a/params.json"), slurp(s / "d/params.json"));
}

TEST(TrainCommand, DefaultsFollowTables2And3) {
  Scratch s("defaults");
  auto run_json = [&](const std::string& args, const std::string& name) {
    const auto r = run_pqrl("train --episodes 1 --quiet " + args + " --out " + s / name);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    return read_json(s / (name + "/run.json"));
  };
  const auto mc = run_json("--env MountainCar-v0 --model softmax", "mc");
  EXPECT_EQ(mc.at("trainer").at("gamma"), 1.0);
  EXPECT_EQ(mc.at("trainer").at("final_beta"), 1.5);
  EXPECT_EQ(mc.at("trainer").at("batch_size"), 10);
  EXPECT_EQ(mc.at("trainer").at("baseline"), true);
  EXPECT_EQ(mc.at("trainer").at("learning_rates"),
            (nlohmann::json{{"phi", 0.01}, {"w", 0.1}, {"lambda", 0.01}}));
  EXPECT_EQ(mc.at("env").at("reward"), "height");
  EXPECT_EQ(mc.at("model").at("model").at("depth"), 6);

  const auto cp_raw = run_json("--env CartPole-v1 --model raw --depth 1", "cpraw");
  EXPECT_EQ(cp_raw.at("trainer").at("learning_rates"),
            (nlohmann::json{{"phi", 0.01}, {"theta", 0.01}, {"lambda", 0.1}}));
  EXPECT_EQ(cp_raw.at("trainer").at("baseline"), false);
  EXPECT_EQ(cp_raw.at("model").at("model").at("depth"), 1);

  const auto sl = run_json("--env SL-PQC --model dnn", "sl");
  EXPECT_EQ(sl.at("trainer").at("gamma"), 0.9);
  EXPECT_EQ(sl.at("trainer").at("learning_rates"), (nlohmann::json{{"weights", 0.01}}));
  EXPECT_EQ(sl.at("model").at("hidden"), (nlohmann::json{16, 16, 16, 16}));
  EXPECT_EQ(read_json(s / "sl/params.json").at("weights").size(), 898u);

  const auto radio = run_json("--env CognitiveRadio --qubits 5 --model softmax", "radio");
  EXPECT_EQ(radio.at("trainer").at("batch_size"), 1);
  EXPECT_EQ(radio.at("trainer").at("learning_rates"),
            (nlohmann::json{{"phi", 0.01}, {"w", 0.1}, {"lambda", 0.1}}));
  EXPECT_EQ(radio.at("env").at("channels"), 5);
  EXPECT_EQ(radio.at("model").at("model").at("qubits"), 5);

  const auto over = run_json(
      "--env Cliffwalk-PQC --model softmax --gamma 0.5 --lr w=0.2 --baseline on --final-beta 2",
      "over");
  EXPECT_EQ(over.at("trainer").at("gamma"), 0.5);
  EXPECT_EQ(over.at("trainer").at("final_beta"), 2.0);
  EXPECT_EQ(over.at("trainer").at("baseline"), true);
  EXPECT_EQ(over.at("trainer").at("learning_rates").at("w"), 0.2);
  EXPECT_EQ(over.at("trainer").at("learning_rates").at("lambda"), 0.1);
}

TEST(TrainCommand, ModelFileTrainsLikeThePresetItDescribes) {
  Scratch s("modelfile");
  const std::string common = "train --env CartPole-v1 --episodes 20 --seed 3 --quiet";
  ASSERT_EQ(
      run_pqrl(common + " --model cartpole-softmax --depth 1 --out " + s / "preset").exit_code, 0);
  const auto model = read_json(s / "preset/run.json").at("model").at("model");
  EXPECT_EQ(model.at("depth"), 1);
  pqrl::write_file_atomically(s.dir / "model.json", model.dump());
  const auto r = run_pqrl(common + " --json --model " + s / "model.json" + " --out " + s / "file");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("num_parameters"), 31);
  EXPECT_EQ(curve_without_wall(s / "file/curve.csv"), curve_without_wall(s / "preset/curve.csv"));
  EXPECT_EQ(slurp(s / "file/params.json"), slurp(s / "preset/params.json"));
}

TEST(TrainCommand, DnnShapeOptions) {
  Scratch s("dnn");
  const auto r = run_pqrl(
      "train --env CartPole-v1 --model dnn --hidden 8 --activation tanh --episodes 10 --quiet "
      "--json --out " +
      s / "run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // (4 + 1)·8 + (8 + 1)·2 weights and biases.
  EXPECT_EQ(nlohmann::json::parse(r.out).at("num_parameters"), 58);
  EXPECT_EQ(read_json(s / "run/params.json").at("weights").size(), 58u);
  EXPECT_EQ(read_json(s / "run/run.json").at("model").at("activation"), "tanh");
  const auto bad = run_pqrl(
      "train --env CartPole-v1 --model dnn --activation sigmoid --episodes 1 --quiet --out " +
      s / "x");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("unknown activation 'sigmoid'"));
}

TEST(TrainCommand, BadInputIsExitTwoWithOneLine) {
  Scratch s("bad");
  auto expect_bad = [&](const std::string& args, const std::string& message) {
    const auto r = run_pqrl("train --episodes 1 --quiet " + args + " --out " + s / "x");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  expect_bad("--env Pong-v5 --model softmax", "unknown environment 'Pong-v5'");
  expect_bad("--env CartPole-v1 --model nonsense", "--model 'nonsense' is neither a preset");
  expect_bad("--env CartPole-v1 --model softmax --lr weights=0.1", "no parameter group 'weights'");
  expect_bad("--env CartPole-v1 --model softmax --reward height",
             "--reward applies to MountainCar-v0 only");
  expect_bad("--env CognitiveRadio --model raw", "no RAW-PQC preset for CognitiveRadio");
  expect_bad("--env CartPole-v1 --model softmax --gamma 2", "gamma 2 outside [0, 1]");
  expect_bad("--model softmax", "--env and --model are required");
  expect_bad("--env CartPole-v1 --model softmax --resume " + s / "nowhere", "drop --env");
}

// Issue 15: a finished 600-episode run was silently replaced by a 10-episode one.
TEST(TrainFolder, AFolderHoldingARunIsRefusedUnlessForce) {
  Scratch s("existing");
  const std::string out = s / "run";
  ASSERT_EQ(
      run_pqrl("train --env CartPole-v1 --model softmax --episodes 30 --seed 1 --quiet --out " +
               out)
          .exit_code,
      0);
  std::vector<std::string> before;
  for (const char* name : {"run.json", "checkpoint.json", "curve.csv", "params.json"})
    before.push_back(slurp(s.dir / "run" / name));
  const auto refused = run_pqrl(
      "train --env CartPole-v1 --model softmax --episodes 10 --seed 2 --quiet --out " + out);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("the folder '" + out + "' already holds a run"));
  EXPECT_THAT(refused.err, HasSubstr("--resume " + out));
  EXPECT_THAT(refused.err, HasSubstr("--force"));
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  std::size_t k = 0;
  for (const char* name : {"run.json", "checkpoint.json", "curve.csv", "params.json"})
    EXPECT_EQ(slurp(s.dir / "run" / name), before[k++]) << name << " was changed";

  // --force replaces the run: every file is the new run's, as in a fresh folder.
  const auto forced = run_pqrl(
      "train --env CartPole-v1 --model softmax --episodes 10 --seed 2 --quiet --force --out " +
      out);
  ASSERT_EQ(forced.exit_code, 0) << forced.err;
  ASSERT_EQ(
      run_pqrl("train --env CartPole-v1 --model softmax --episodes 10 --seed 2 --quiet --out " +
               s / "fresh")
          .exit_code,
      0);
  EXPECT_EQ(read_json(out + "/run.json").at("seeds").at("seed"), 2);
  EXPECT_EQ(read_json(out + "/checkpoint.json").at("episodes_done"), 10);
  EXPECT_EQ(curve_without_wall(out + "/curve.csv"), curve_without_wall(s / "fresh/curve.csv"));
  EXPECT_EQ(slurp(out + "/params.json"), slurp(s / "fresh/params.json"));
  EXPECT_EQ(slurp(out + "/run.json"), slurp(s / "fresh/run.json"));
}

TEST(TrainFolder, RunJsonAndCheckpointOfDifferentRunsAreRefused) {
  Scratch s("disagree");
  const std::string common = "train --env CartPole-v1 --model softmax --episodes 20 --quiet";
  ASSERT_EQ(run_pqrl(common + " --seed 1 --out " + s / "a").exit_code, 0);
  ASSERT_EQ(run_pqrl(common + " --seed 2 --out " + s / "b").exit_code, 0);
  // What the old train left when killed before its first checkpoint: the new run.json
  // beside the old run's checkpoint.
  pqrl::write_file_atomically(s.dir / "a" / "run.json", slurp(s / "b/run.json"));
  const auto r = run_pqrl("train --quiet --resume " + s / "a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the folder '" + s / "a" +
                               "' holds a run.json and a checkpoint.json of different runs"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Issue 15: --resume of a run killed before its first checkpoint was exit 1, "cannot
// open checkpoint.json"; it now starts the run from run.json, to the same results.
TEST(TrainFolder, ResumeOfARunKilledBeforeItsFirstCheckpointStartsFromRunJson) {
  Scratch s("early");
  // One checkpoint only, at the end: any kill before the end leaves run.json alone.
  const std::string common =
      "train --env CartPole-v1 --model softmax --episodes 600 --seed 9 --checkpoint-every 1000 "
      "--quiet";
  ASSERT_EQ(run_pqrl(common + " --out " + s / "whole").exit_code, 0);
  const pid_t pid = pqrl::testing::spawn_pqrl(common + " --out " + s / "killed");
  ASSERT_GT(pid, 0);
  while (!fs::exists(s / "killed/run.json")) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "pqrl ended before writing run.json";
    ::usleep(200);
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const int status = pqrl::testing::wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run finished first";
  ASSERT_FALSE(fs::exists(s / "killed/checkpoint.json"));
  const auto resumed = run_pqrl("train --quiet --threads 2 --resume " + s / "killed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(curve_without_wall(s / "killed/curve.csv"), curve_without_wall(s / "whole/curve.csv"));
  EXPECT_EQ(slurp(s / "killed/params.json"), slurp(s / "whole/params.json"));
  // A folder with neither file holds no run: its checkpoint is named as missing.
  fs::create_directories(s.dir / "empty");
  const auto empty = run_pqrl("train --quiet --resume " + s / "empty");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_THAT(empty.err, HasSubstr("cannot read checkpoint '" + s / "empty/checkpoint.json" +
                                   "': no such file"));
}

// 64-bit FNV-1a, written out here as the independent truth of the folder-name hash.
std::uint64_t fnv1a_64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

TEST(TrainFolder, DefaultFolderNameHashesEverySetting) {
  Scratch s("names");
  auto run_in = [&](const std::string& args) {
    const std::string command = "cd " + s.dir.string() + " && " + PQRL_CLI_PATH +
                                " train --env CartPole-v1 --model softmax --episodes 1 --seed 3 "
                                "--quiet --json " +
                                args + " >out.json 2>err.txt";
    EXPECT_EQ(std::system(command.c_str()), 0) << slurp(s / "err.txt");
    return nlohmann::json::parse(slurp(s / "out.json")).at("out").get<std::string>();
  };
  const std::string plain = run_in("");
  const std::string other_gamma = run_in("--gamma 0.99");
  const std::string other_checkpoints = run_in("--checkpoint-every 3");
  EXPECT_NE(plain, other_gamma);
  EXPECT_NE(plain, other_checkpoints);
  EXPECT_NE(other_gamma, other_checkpoints);
  for (const auto& name : {plain, other_gamma, other_checkpoints}) {
    ASSERT_EQ(name.rfind("train-CartPole-v1-softmax-3-", 0), 0u) << name;
    const auto run = read_json(s / (name + "/run.json"));
    EXPECT_EQ(name.substr(std::string("train-CartPole-v1-softmax-3-").size()),
              fmt_hex8(fnv1a_64(run.dump()) >> 32))
        << name;
  }
  // The same settings again: the same folder, which now holds a run.
  const std::string command = "cd " + s.dir.string() + " && " + PQRL_CLI_PATH +
                              " train --env CartPole-v1 --model softmax --episodes 1 --seed 3 "
                              "--quiet >/dev/null 2>err.txt";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_THAT(slurp(s / "err.txt"), HasSubstr("'" + plain + "' already holds a run"));
}

}  // namespace

namespace {

// Issue 14 §1: training from shots, with the measurement budget reported.
TEST(TrainCli, ShotsRunReportsTheShotBudget) {
  Scratch s("shots");
  const auto r = run_pqrl(
      "train --env CartPole-v1 --model softmax --depth 1 --episodes 4 --batch-size 2 --seed 4 "
      "--shots 20 --json --quiet --out " +
      s / "a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const long long circuits = j.at("circuits_per_step");
  // cartpole-softmax at depth 1: 16 φ, 6 θ (all-to-all Rzz), 8 λ; 1 + 2·30 circuits.
  EXPECT_EQ(circuits, 61);
  EXPECT_EQ(j.at("shots_per_step"), 20 * circuits);
  long long steps = 0, column_total = 0;
  const auto rows = read_csv(s / "a/curve.csv");
  ASSERT_EQ(rows.front().cells.back(), "shots");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    steps += std::stoll(rows[i].cells[2]);
    column_total += std::stoll(rows[i].cells.back());
  }
  EXPECT_EQ(j.at("steps"), steps);
  EXPECT_EQ(j.at("shots_total"), steps * 20 * circuits);
  EXPECT_EQ(column_total, steps * 20 * circuits);
  const auto run = nlohmann::json::parse(slurp(s / "a/run.json"));
  EXPECT_EQ(run.at("trainer").at("shots"), 20);
  EXPECT_EQ(run.at("trainer").at("gradient"), "parameter-shift");
  // The same seed with --threads 2 trains the same agent.
  ASSERT_EQ(run_pqrl("train --env CartPole-v1 --model softmax --depth 1 --episodes 4 "
                     "--batch-size 2 --seed 4 --shots 20 --threads 2 --quiet --out " +
                     s / "b")
                .exit_code,
            0);
  EXPECT_EQ(slurp(s / "a/params.json"), slurp(s / "b/params.json"));
  // Every column but wall_seconds (the sixth; "shots" comes after it).
  const auto b_rows = read_csv(s / "b/curve.csv");
  ASSERT_EQ(b_rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto a_cells = rows[i].cells, b_cells = b_rows[i].cells;
    ASSERT_EQ(a_cells.size(), 7u);
    a_cells.erase(a_cells.begin() + 5);
    b_cells.erase(b_cells.begin() + 5);
    EXPECT_EQ(a_cells, b_cells) << i;
  }
}

TEST(TrainCli, ShotsAndNoiseBadValuesAreExitTwoWithOneLine) {
  Scratch s("shots_bad");
  auto expect_bad = [&](const std::string& args, const std::string& message) {
    const auto r =
        run_pqrl("train --env CartPole-v1 --episodes 1 --quiet " + args + " --out " + s / "x");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  expect_bad("--model softmax --shots 0", "--shots: 0 outside [1, 10000000]");
  expect_bad("--model softmax --shots -3", "--shots: -3 outside [1, 10000000]");
  expect_bad("--model softmax --shots 2.5", "--shots: '2.5' is not a decimal integer");
  expect_bad("--model softmax --shots 10 --gradient adjoint",
             "--gradient adjoint (exact) cannot be combined with --shots 10");
  expect_bad("--model softmax --noise depolarizing:0.01 --gradient adjoint",
             "--gradient adjoint (exact) cannot be combined with --noise depolarizing:0.01");
  expect_bad("--model softmax --noise depolarizing:1.5", "probability 1.5 is outside [0, 1]");
  expect_bad("--model softmax --noise bitflip:0.1", "unknown channel 'bitflip'");
  expect_bad("--model softmax --noise " + s / "missing.json", "missing.json");
  expect_bad("--model softmax --trajectories 3", "--trajectories applies under --noise only");
  expect_bad("--model softmax --noise depolarizing:0.01 --trajectories 0",
             "--trajectories: 0 outside [1, 100000]");
  expect_bad("--model dnn --shots 5", "apply to PQC models, not to --model dnn");
  EXPECT_FALSE(fs::exists(s / "x"));
}

// Issue 14 §2: training under noise, the model given as a spec string or a JSON file.
TEST(TrainCli, NoiseFromASpecOrAFileTrainsTheSameAgent) {
  Scratch s("noise");
  pqrl::write_file_atomically(s / "noise.json", R"({"depolarizing": 0.02})");
  const std::string common =
      "train --env CartPole-v1 --model softmax --depth 1 --episodes 2 --batch-size 2 --seed 6 "
      "--trajectories 2 --quiet --json ";
  const auto a = run_pqrl(common + "--noise depolarizing:0.02 --out " + s / "a");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(
      run_pqrl(common + "--noise " + s / "noise.json" + " --threads 2 --out " + s / "b").exit_code,
      0);
  EXPECT_EQ(slurp(s / "a/params.json"), slurp(s / "b/params.json"));
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j.at("noise"), "depolarizing:0.02");
  EXPECT_EQ(j.at("trajectories_per_circuit"), 2);
  const auto run = nlohmann::json::parse(slurp(s / "a/run.json"));
  EXPECT_EQ(run.at("trainer").at("noise"), "depolarizing:0.02");
  // The noiseless parameter-shift run of the same seed is another agent.
  ASSERT_EQ(run_pqrl("train --env CartPole-v1 --model softmax --depth 1 --episodes 2 "
                     "--batch-size 2 --seed 6 --gradient parameter-shift --quiet --out " +
                     s / "c")
                .exit_code,
            0);
  EXPECT_NE(slurp(s / "a/params.json"), slurp(s / "c/params.json"));
}

}  // namespace

namespace {

// Appendix C.2's non-diagonal observables in a model file: trains on the adjoint path,
// and with shots counts every measurement setting in the budget.
TEST(TrainCli, PauliModelFileTrainsAndCountsItsMeasurementSettings) {
  Scratch s("pauli");
  // X0X1Z2Z3 and Y2Y3 clash on qubit 2 (two settings), plus the Z setting of Z0Z1Z2Z3.
  const std::string model = R"({"qubits": 4, "depth": 1, "topology": "all-to-all",
    "trainable_entanglement": true, "kind": "softmax",
    "observables": [[{"pauli": "XXZZ", "qubits": [0, 1, 2, 3], "weight": 0}],
                    [{"pauli": "YY", "qubits": [2, 3], "weight": 1},
                     {"z": [0, 1, 2, 3], "coefficient": -1, "weight": 0}]]})";
  pqrl::write_file_atomically(s.dir / "pauli.json", model);
  const std::string common = "train --env CartPole-v1 --model " + s / "pauli.json";
  const auto r = run_pqrl(common + " --episodes 10 --seed 3 --json --quiet --out " + s / "a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("num_parameters"), 30 + 2);
  EXPECT_EQ(read_json(s / "a/params.json").at("w").size(), 2u);
  EXPECT_EQ(read_csv(s / "a/curve.csv").size(), 11u);  // header + 10 episodes
  const auto shots =
      run_pqrl(common + " --episodes 2 --seed 3 --shots 10 --json --quiet --out " + s / "b");
  ASSERT_EQ(shots.exit_code, 0) << shots.err;
  const auto j = nlohmann::json::parse(shots.out);
  EXPECT_EQ(j.at("settings_per_circuit"), 3);
  EXPECT_EQ(j.at("shots_per_step"), 10 * 3 * 61);
  EXPECT_EQ(j.at("shots_total"), j.at("steps").get<long long>() * 10 * 3 * 61);
  const auto noisy =
      run_pqrl(common + " --episodes 1 --noise readout:0.01 --quiet --out " + s / "c");
  EXPECT_EQ(noisy.exit_code, 2) << noisy.err;
  EXPECT_THAT(noisy.err, HasSubstr("with non-diagonal observables (X or Y letters) is not "
                                   "supported"));
}

// Issue 12 §2: Sec. 3.2's fixed λ and fixed w (Fig. 6), and RAW-PQC agents on the
// PQC-generated environments (Fig. 9).
TEST(TrainCli, FixedLambdaAndWeightsKeepTheirGroupsAtOne) {
  Scratch s("fixed");
  const std::string common =
      "train --env CartPole-v1 --model softmax --depth 1 --episodes 20 --seed 8 --quiet ";
  ASSERT_EQ(run_pqrl(common + "--out " + s / "free").exit_code, 0);
  const auto r = run_pqrl(common + "--fixed-lambda --out " + s / "lambda");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto free = read_json(s / "free/params.json");
  const auto fixed = read_json(s / "lambda/params.json");
  for (const auto& x : fixed.at("lambda")) EXPECT_EQ(x.get<double>(), 1.0);
  EXPECT_NE(free.at("lambda"), fixed.at("lambda"));
  EXPECT_NE(fixed.at("phi"), free.at("phi"));  // trained (and on another path than free's)
  EXPECT_NE(fixed.at("w"), nlohmann::json::parse("[1.0]"));
  EXPECT_EQ(read_json(s / "lambda/run.json").at("trainer").at("fixed_groups"),
            nlohmann::json::parse(R"(["lambda"])"));
  EXPECT_FALSE(read_json(s / "free/run.json").at("trainer").contains("fixed_groups"));
  // Both flags; --resume continues such a run from its checkpoint.
  ASSERT_EQ(run_pqrl(common + "--fixed-lambda --fixed-weights --out " + s / "both").exit_code, 0);
  const auto both = read_json(s / "both/params.json");
  EXPECT_EQ(both.at("w"), nlohmann::json::parse("[1.0]"));
  for (const auto& x : both.at("lambda")) EXPECT_EQ(x.get<double>(), 1.0);
  ASSERT_EQ(run_pqrl("train --resume " + s / "both" + " --episodes 30 --quiet").exit_code, 0);
  EXPECT_EQ(read_json(s / "both/params.json").at("w"), nlohmann::json::parse("[1.0]"));
  EXPECT_EQ(read_csv(s / "both/curve.csv").size(), 31u);
}

TEST(TrainCli, RawTrainsOnSlPqcAndCliffwalkPqc) {
  Scratch s("raw_pqc");
  for (const std::string env : {"SL-PQC", "Cliffwalk-PQC"}) {
    const auto r = run_pqrl("train --env " + env +
                            " --model raw --episodes 20 --seed 2 --quiet --json --out " + s / env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("num_parameters"), 36);  // 20 φ + 16 λ
    const auto run = read_json(s / (env + "/run.json"));
    EXPECT_EQ(run.at("model").at("preset"), env == "SL-PQC" ? "sl-pqc-raw" : "cliffwalk-pqc-raw");
    EXPECT_EQ(run.at("model").at("model").at("projectors"),
              nlohmann::json::parse("[[0, 3], [1, 2]]"));
    const auto params = read_json(s / (env + "/params.json"));
    EXPECT_EQ(params.at("phi").size(), 20u);
    EXPECT_EQ(params.at("lambda").size(), 16u);
    EXPECT_EQ(params.at("w"), nlohmann::json::array());  // RAW-PQC: no weights
    EXPECT_EQ(read_csv(s / (env + "/curve.csv")).size(), 21u);
    // The trained agent evaluates with its own settings.
    const auto eval = run_pqrl("eval --run " + s / env + " --episodes 5 --json");
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
  }
}

TEST(TrainCli, DefaultRunsAreThoseOfTheBuildBeforeTheFixedGroups) {
  // Final means and default folder names (settings hashes) printed by commit 68c4a5a.
  Scratch s("golden");
  auto run_in = [&](const std::string& args) {
    const std::string command = "cd " + s.dir.string() + " && " + PQRL_CLI_PATH + " train " + args +
                                " --quiet --json >out.json 2>err.txt";
    EXPECT_EQ(std::system(command.c_str()), 0) << slurp(s / "err.txt");
    return nlohmann::json::parse(slurp(s / "out.json"));
  };
  const auto cp = run_in("--env CartPole-v1 --model softmax --episodes 20 --seed 1");
  EXPECT_EQ(cp.at("out"), "train-CartPole-v1-softmax-1-ef82928b");
  EXPECT_EQ(cp.at("final_mean_last_10"), 30.0);
  const auto sl = run_in("--env SL-PQC --model softmax --episodes 20 --seed 2");
  EXPECT_EQ(sl.at("out"), "train-SL-PQC-softmax-2-19924457");
  EXPECT_EQ(sl.at("final_mean_last_10"), 2.8);
  const auto mc = run_in("--env MountainCar-v0 --model raw --depth 2 --episodes 10 --seed 3");
  EXPECT_EQ(mc.at("out"), "train-MountainCar-v0-raw-3-20fd80de");
  EXPECT_EQ(mc.at("final_mean_last_10"), -173.28340608045573);
}

TEST(TrainCli, FixedGroupBadValuesAreExitTwoWithOneLine) {
  Scratch s("fixed_bad");
  auto expect_bad = [&](const std::string& args, const std::string& message) {
    const auto r = run_pqrl("train --episodes 1 --quiet " + args + " --out " + s / "x");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  expect_bad("--env CartPole-v1 --model dnn --fixed-lambda",
             "fixed encoding weights (lambda) apply to PQC models, not to the dnn");
  expect_bad("--env CartPole-v1 --model raw --fixed-weights", "a RAW-PQC has no weights w");
  expect_bad("--env CartPole-v1 --model softmax --fixed-lambda --lr lambda=0.2",
             "a learning rate for group 'lambda' has no effect: the group is fixed");
  expect_bad("--env Acrobot-v1 --model acrobot-softmax --fixed-weights",
             "every action of this model measures the same observable");
  expect_bad("--env CartPole-v1 --model softmax --fixed-lambda=maybe", "--fixed-lambda");
  EXPECT_FALSE(fs::exists(s / "x"));
}

}  // namespace

// Issue 16: `--simulator fused` trains an 8-channel CognitiveRadio agent (8 qubits: the
// Euler pass) to the op-by-op run's curve, records the choice in run.json and the JSON
// summary, and a bad name or a DNN model is a usage error naming it.
TEST(TrainCli, FusedSimulatorTrainsToTheOpByOpCurveAndIsRecorded) {
  Scratch s("fused");
  std::string observables;
  for (int q = 0; q < 8; ++q)
    observables += fmt::format("{}[{{\"z\": [{}], \"weight\": {}}}]", q ? ", " : "", q, q);
  pqrl::write_file_atomically(s.dir / "radio8.json",
                              fmt::format(R"({{"qubits": 8, "depth": 2, "topology": "circular",
        "trainable_entanglement": true, "kind": "softmax", "observables": [{}]}})",
                                          observables));
  const std::string common = "train --env CognitiveRadio --channels 8 --model " +
                             s / "radio8.json" + " --episodes 10 --seed 2 --json --quiet --out ";
  const auto exact = run_pqrl(common + s / "a");
  ASSERT_EQ(exact.exit_code, 0) << exact.err;
  const auto fused = run_pqrl(common + s / "b --simulator fused");
  ASSERT_EQ(fused.exit_code, 0) << fused.err;
  EXPECT_FALSE(nlohmann::json::parse(exact.out).contains("simulator"));
  EXPECT_EQ(nlohmann::json::parse(fused.out).at("simulator"), "fused");
  EXPECT_FALSE(read_json(s / "a/run.json").at("trainer").contains("simulator"));
  EXPECT_EQ(read_json(s / "b/run.json").at("trainer").at("simulator"), "fused");
  // Episode returns are the same (rounding never flips an action in 10 episodes here).
  const auto a = read_csv(s / "a/curve.csv");
  const auto b = read_csv(s / "b/curve.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_EQ(a[i].cells.at(1), b[i].cells.at(1)) << i;
  const auto bad = run_pqrl(common + s / "c --simulator euler");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("euler"));
  const auto dnn = run_pqrl(
      "train --env CognitiveRadio --model dnn --episodes 2 --quiet --simulator fused --out " +
      s / "d");
  EXPECT_EQ(dnn.exit_code, 2);
  EXPECT_THAT(dnn.err, HasSubstr("not to the dnn"));
}
