// train command group: `pqrl train` runs REINFORCE (learners/rl) on an environment of
// envs/registry.hpp with a PQC preset, a PQC model file, or a DNN policy. The paper's
// settings (Tables 2-3) and the run description live in learners/rl/run_spec.hpp; this
// file maps flags onto a RunRequest, trains through ReinforceTrainer::run and prints.
//
// A run is fully described by one JSON object ("run"), stored in run.json and in every
// checkpoint, so `--resume DIR` rebuilds exactly the same run. One run per folder: the
// folder is locked for the whole run (core/run_folder.hpp), a folder holding a run is
// refused unless --resume or --force, and its run.json and checkpoint must agree.
// `--resume DIR --episodes N` extends a run (learners/rl/run_extension.hpp); SIGINT or
// SIGTERM writes a final checkpoint after the batch under way and exits 130 / 143.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "examples/pqrl/cli.hpp"
#include "examples/pqrl/stop_signals.hpp"
#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/parallel.hpp"
#include "pqrl/core/run_folder.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_extension.hpp"
#include "pqrl/learners/rl/run_spec.hpp"
#include "pqrl/quantum/noise.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace pqrl::cli {

namespace {

namespace fs = std::filesystem;
namespace policies = learners::policies;
namespace rl = learners::rl;

/// What the command line sets beyond the run request itself.
struct TrainArgs {
  rl::RunRequest request;
  std::string model;
  std::string out;
  std::string resume;
  std::vector<std::string> learning_rates;  // group=rate items
  std::vector<std::string> obs_scale;       // numbers, or the one word "none"
  std::string noise;                        // a spec string or a JSON file
  int threads = 1;
  bool force = false;
  bool json = false;
  bool quiet = false;
};

bool is_model_name(const std::string& model) {
  if (model == "softmax" || model == "raw" || model == "dnn") return true;
  for (const auto& name : policies::preset_names()) {
    if (name == model) return true;
  }
  return false;
}

/// The run request of the command line: flags checked in the user's terms, then the
/// paper's settings filled in by the library.
rl::RunSpec resolve_run(TrainArgs& a, const CLI::App& cmd) {
  rl::RunRequest& r = a.request;
  rl::paper_settings(r.env);  // names an unknown environment first
  if (cmd.count("--reward") > 0 && r.env != "MountainCar-v0")
    throw UsageError(fmt::format("train: --reward applies to MountainCar-v0 only, not {}", r.env));
  if (cmd.count("--channels") > 0 && r.env != "CognitiveRadio")
    throw UsageError(
        fmt::format("train: --channels applies to CognitiveRadio only, not {}", r.env));
  r.model = a.model;
  if (!is_model_name(a.model)) {
    if (!fs::exists(a.model)) {
      std::string names = "dnn, softmax, raw";
      for (const auto& name : policies::preset_names()) names += ", " + name;
      throw UsageError(fmt::format("train: --model '{}' is neither a preset ({}) nor a model file",
                                   a.model, names));
    }
    if (r.depth != 0) throw UsageError("train: --depth applies to presets, not to a model file");
    const auto json = read_json_file(a.model, "--model");
    r.pqc_model =
        interpret_file(a.model, "--model", [&] { return policies::model_from_json(json); });
  }
  for (const auto& item : a.learning_rates) {
    const auto eq = item.find('=');
    r.learning_rates[item.substr(0, eq)] = std::stod(item.substr(eq + 1));  // checked by --lr
  }
  if (a.obs_scale == std::vector<std::string>{"none"}) {
    r.observation_scale = std::vector<double>{};
  } else if (!a.obs_scale.empty()) {
    std::vector<double> scale;
    for (const auto& item : a.obs_scale) {
      if (item == "none") throw UsageError("train: --obs-scale: 'none' stands alone");
      scale.push_back(std::stod(item));  // checked by --obs-scale
    }
    r.observation_scale = scale;
  }
  if (!a.noise.empty()) {
    // A file when it names one (or ends in .json), else a spec string.
    if (a.noise.ends_with(".json") || fs::is_regular_file(a.noise)) {
      const auto json = read_json_file(a.noise, "noise model");
      r.noise = quantum::NoiseModel::from_json(json, fmt::format("noise model '{}'", a.noise));
    } else {
      try {
        r.noise = quantum::NoiseModel::parse(a.noise);
      } catch (const std::invalid_argument& e) {
        throw UsageError(fmt::format("train: --noise: {}", e.what()));
      }
    }
  }
  if (cmd.count("--trajectories") > 0 && (!r.noise || r.noise->noiseless()))
    throw UsageError("train: --trajectories applies under --noise only");
  if (r.gradient == rl::GradientMethod::adjoint && (r.shots || (r.noise && !r.noise->noiseless())))
    throw UsageError(fmt::format(
        "train: --gradient adjoint (exact) cannot be combined with {}; use --gradient "
        "parameter-shift or drop --gradient",
        r.shots ? fmt::format("--shots {}", *r.shots) : fmt::format("--noise {}", a.noise)));
  if (a.model == "dnn" && (r.shots || r.noise || r.gradient))
    throw UsageError(
        "train: --shots, --noise and --gradient apply to PQC models, not to --model dnn");
  return rl::paper_run_spec(r);
}

void print_progress(const rl::BatchReport& report, long start_episodes,
                    std::chrono::steady_clock::time_point t0) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate =
      static_cast<double>(report.episodes_done - start_episodes) / std::max(seconds, 1e-9);
  const double eta =
      static_cast<double>(report.episodes_total - report.episodes_done) / std::max(rate, 1e-9);
  std::cerr << fmt::format(
      "episode {}/{}  mean(last 10) {:.2f}  {:.1f} episodes/s  ETA {:.0f} s{}\n",
      report.episodes_done, report.episodes_total, report.mean_last_10, rate, eta,
      report.shots_used > 0 ? fmt::format("  shots {}", report.shots_used) : std::string());
}

// The files a run keeps in its folder.
constexpr const char* run_files[] = {"checkpoint.json", "curve.csv", "params.json", "run.json"};

// The run description of a run folder being resumed, and its checkpoint (null when the
// run was killed before its first one: it then starts from run.json). Refuses a folder
// whose run.json and checkpoint describe different runs; a folder with neither file is
// refused as "cannot read checkpoint …: no such file".
rl::RunSpec read_run_folder(const fs::path& out, nlohmann::json& checkpoint) {
  const fs::path checkpoint_file = out / "checkpoint.json";
  const fs::path run_file = out / "run.json";
  std::error_code ec;
  const bool has_checkpoint = fs::exists(checkpoint_file, ec);
  const bool has_run = fs::exists(run_file, ec);
  nlohmann::json run;
  if (has_run) run = read_json_file(run_file, "run file");
  if (has_run && !has_checkpoint) {
    return interpret_file(run_file, "run file", [&] { return rl::run_spec_from_json(run); });
  }
  checkpoint = read_json_file(checkpoint_file, "checkpoint");
  auto spec = interpret_file(checkpoint_file, "checkpoint", [&] {
    if (!checkpoint.is_object() || !checkpoint.contains("run"))
      throw std::invalid_argument("not a pqrl train checkpoint (no \"run\")");
    return rl::run_spec_from_json(checkpoint.at("run"));
  });
  if (has_run && run != checkpoint.at("run")) {
    throw UsageError(fmt::format(
        "train: the folder '{}' holds a run.json and a checkpoint.json of different runs; "
        "start the run again with --force, or use another --out",
        out.string()));
  }
  return spec;
}

// Locks a new run's folder and clears the run it holds, if --force allows it.
pqrl::FolderLock claim_run_folder(const fs::path& out, bool force) {
  pqrl::FolderLock lock(out);
  pqrl::remove_stale_temporaries(lock);
  std::error_code ec;
  bool holds_run = false;
  for (const char* name : run_files) holds_run = holds_run || fs::exists(out / name, ec);
  if (holds_run && !force) {
    throw UsageError(
        fmt::format("train: the folder '{}' already holds a run; continue it with --resume "
                    "{} or replace it with --force",
                    out.string(), out.string()));
  }
  // The old run's files go before the new run.json is written, so the folder never
  // pairs the new run.json with the old run's checkpoint or curve.
  for (const char* name : run_files) {
    if (fs::remove(out / name, ec); ec) {
      throw std::runtime_error(
          fmt::format("train: cannot remove '{}': {}", (out / name).string(), ec.message()));
    }
  }
  return lock;
}

// `--resume DIR --episodes N`: the run in DIR extended to N episodes (the library refuses
// an extension that would not equal a run of N from the start), its checkpoint and
// run.json rewritten as that run's before training goes on.
void extend_run_folder(const fs::path& out, rl::RunSpec& spec, nlohmann::json& checkpoint,
                       long episodes) {
  const bool has_beta = rl::make_policy(spec, *rl::make_env(spec))->has_beta();
  auto extended = rl::extend_run(spec, checkpoint, episodes, has_beta);
  if (extended.spec.trainer.episodes == spec.trainer.episodes) return;
  spec = std::move(extended.spec);
  checkpoint = std::move(extended.checkpoint);
  if (checkpoint.is_object())
    pqrl::write_file_atomically(out / "checkpoint.json", checkpoint.dump());
  pqrl::write_file_atomically(out / "run.json", rl::to_json(spec).dump(2) + "\n");
}

void run_train(TrainArgs& a, const CLI::App& cmd) {
  rl::RunSpec spec;
  nlohmann::json checkpoint;
  fs::path out;
  // Held to the end: a second run on this folder (train, --resume) exits 2 meanwhile.
  std::optional<pqrl::FolderLock> lock;
  if (!a.resume.empty()) {
    for (const auto* option : cmd.get_options()) {
      const std::string name = option->get_name();
      if (option->count() > 0 && name != "--resume" && name != "--threads" && name != "--json" &&
          name != "--quiet" && name != "--episodes") {
        throw UsageError(fmt::format(
            "train: --resume takes every setting from the checkpoint (--episodes N extends "
            "the run); drop {}",
            name));
      }
    }
    out = a.resume;
    std::error_code ec;
    if (!fs::is_directory(out, ec))
      throw UsageError(fmt::format("train: --resume '{}' is not a directory", out.string()));
    lock.emplace(out);
    pqrl::remove_stale_temporaries(*lock);
    spec = read_run_folder(out, checkpoint);
    if (cmd.count("--episodes") > 0) extend_run_folder(out, spec, checkpoint, a.request.episodes);
  } else {
    if (a.request.env.empty() || a.model.empty())
      throw UsageError("train: --env and --model are required (or --resume DIR)");
    spec = resolve_run(a, cmd);
    out = a.out.empty() ? fs::path(fmt::format("train-{}-{}-{}-{}", a.request.env,
                                               fs::path(a.model).stem().string(), a.request.seed,
                                               rl::run_settings_hash(spec)))
                        : fs::path(a.out);
  }
  const nlohmann::json run = rl::to_json(spec);
  // Start (and join) the worker threads once before anything is written, so a machine
  // that cannot give --threads threads is an error (exit 1) with no run folder made.
  pqrl::parallel_for(static_cast<std::size_t>(a.threads), a.threads, [](std::size_t, int) {});

  auto env = rl::make_env(spec);
  auto policy = rl::make_policy(spec, *env);
  rl::TrainerConfig config = spec.trainer;
  config.threads = a.threads;
  rl::ReinforceTrainer trainer(*env, *policy, config);
  // A new run claims its folder once its settings are known to be good (a refused
  // command line leaves no folder behind).
  if (!lock) lock.emplace(claim_run_folder(out, a.force));
  if (!checkpoint.is_null()) {
    interpret_file(out / "checkpoint.json", "checkpoint", [&] {
      trainer.restore(checkpoint);
      return 0;
    });
  } else if (a.resume.empty()) {
    // Until the first checkpoint, run.json alone describes the run: --resume starts it
    // again from there.
    pqrl::write_file_atomically(out / "run.json", run.dump(2) + "\n");
  }

  rl::RunOptions options;
  options.checkpoint_every_batches = spec.checkpoint_every_batches;
  options.checkpoint_file = out / "checkpoint.json";
  options.curve_file = out / "curve.csv";
  options.run_description = run;
  const long start_episodes = trainer.episodes_done();
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0 - std::chrono::seconds(10);
  // SIGINT/SIGTERM: the batch under way finishes, a final checkpoint is written, and
  // the command exits 128 + signal; --resume continues exactly where it stopped.
  const StopSignals stop;
  options.on_batch = [&](const rl::BatchReport& report) {
    if (const int signal = stop.received(); signal != 0 && !trainer.finished()) {
      pqrl::write_file_atomically(options.checkpoint_file,
                                  trainer.checkpoint_json(options.run_description).dump());
      pqrl::write_file_atomically(options.curve_file, rl::curve_csv(trainer.curve()));
      throw Interrupted(signal, fmt::format("train: stopped by {} after {} of {} episodes; the "
                                            "checkpoint in {} holds them; continue with "
                                            "pqrl train --resume {}",
                                            signal_name(signal), trainer.episodes_done(),
                                            spec.trainer.episodes, out.string(), out.string()));
    }
    const auto now = std::chrono::steady_clock::now();
    if (!a.quiet && (now - last_print >= std::chrono::seconds(1) || trainer.finished())) {
      last_print = now;
      print_progress(report, start_episodes, t0);
    }
  };
  try {
    trainer.run(options);
  } catch (const rl::TrainingDiverged& e) {
    // Exit 3: nothing is written for the diverged batch, so the last checkpoint (if
    // any) holds finite parameters; no params.json is written.
    const long every = spec.checkpoint_every_batches;
    const long saved_batches = trainer.batches_done() / every * every;
    const std::string kept =
        !fs::exists(options.checkpoint_file)
            ? "no checkpoint had been written yet"
            : fmt::format("the last checkpoint in {} holds the finite parameters of episode {}",
                          out.string(),
                          std::max(start_episodes, std::min(saved_batches * spec.trainer.batch_size,
                                                            spec.trainer.episodes)));
    throw RunFailed(fmt::format("train: {}; {}; lower the learning rate of '{}' (--lr {}=RATE)",
                                e.what(), kept, e.group(), e.group()));
  }
  pqrl::write_file_atomically(out / "params.json",
                              rl::parameters_json(spec, trainer.policy()).dump(2) + "\n");

  const auto& curve = trainer.curve();
  double best = curve.front().mean_last_10;
  for (const auto& r : curve) best = std::max(best, r.mean_last_10);
  if (a.json) {
    nlohmann::json summary = {{"out", out.string()},
                              {"episodes", curve.size()},
                              {"final_mean_last_10", curve.back().mean_last_10},
                              {"best_mean_last_10", best},
                              {"wall_seconds", curve.back().wall_seconds},
                              {"num_parameters", trainer.policy().num_parameters()}};
    if (spec.trainer.simulation != policies::CircuitSimulation::op_by_op)
      summary["simulator"] = policies::circuit_simulation_name(spec.trainer.simulation);
    if (trainer.circuits_per_step() > 0) {
      // The measurement budget (curve.csv's "shots" column has it per episode).
      long long steps = 0;
      for (const auto& r : curve) steps += r.length;
      summary["gradient"] = "parameter-shift";
      summary["circuits_per_step"] = trainer.circuits_per_step();
      summary["steps"] = steps;
      summary["shots_per_circuit"] = spec.trainer.estimation.shots;
      // Non-diagonal observables are measured in several bases per circuit.
      if (trainer.settings_per_circuit() != 1)
        summary["settings_per_circuit"] = trainer.settings_per_circuit();
      summary["shots_per_step"] = trainer.shots_per_step();
      summary["shots_per_episode_mean"] =
          static_cast<double>(trainer.shots_used()) / static_cast<double>(curve.size());
      summary["shots_total"] = trainer.shots_used();
      summary["noise"] = spec.trainer.estimation.noise.to_string();
      if (spec.trainer.estimation.shots == 0 && !spec.trainer.estimation.noise.noiseless())
        summary["trajectories_per_circuit"] = spec.trainer.estimation.trajectories;
    }
    print_json(summary);
  } else {
    std::cout << fmt::format("{}", curve.back().mean_last_10) << '\n';
  }
}

void add_train_commands(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  rl::RunRequest& r = args->request;
  auto* cmd = app.add_subcommand("train",
                                 "REINFORCE on an environment with a PQC preset/model file or a "
                                 "DNN; prints the final mean return of the last 10 episodes. "
                                 "Unset hyperparameters take the paper's Tables 2-3. Exit 3 "
                                 "when training diverges (non-finite gradient or parameters): "
                                 "nothing of that batch is written");
  std::vector<std::string> ids;
  for (const auto& row : rl::paper_settings()) ids.push_back(row.env);
  cmd->add_option("--env", r.env, "environment id: " + CLI::detail::join(ids, ", "));
  cmd->add_option("--model", args->model,
                  "softmax, raw, dnn, a preset name (pqrl pqc presets) or a model JSON file");
  add_integer(cmd, "--depth", r.depth,
              fmt::format("PQC depth (number of encoding layers; 0: the preset's; at most {})",
                          policies::max_model_depth))
      ->capture_default_str()
      ->check(bounded(0, policies::max_model_depth, "the deepest model accepted"));
  add_integer(cmd, "--channels,--qubits", r.channels,
              "CognitiveRadio: number of channels n = qubits (2..5)")
      ->default_str(std::to_string(rl::default_radio_channels));
  add_integer(cmd, "--episodes", r.episodes,
              fmt::format("number of training episodes (at most {}: the checkpoint holds "
                          "the whole curve and must stay readable)",
                          rl::max_episodes))
      ->capture_default_str()
      ->check(bounded(1, rl::max_episodes, "a checkpoint must stay readable"));
  add_integer(cmd, "--seed", r.seed,
              "seed of the run (policy initialisation and trainer derive from it)")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "output directory (default: train-ENV-MODEL-SEED-HASH, HASH = 8 hex digits of "
                  "the FNV-1a hash of all the run's settings, so runs differing in any setting "
                  "never share a folder); a folder that holds a run is refused unless --force")
      ->default_str("train-ENV-MODEL-SEED-HASH");
  cmd->add_option("--resume", args->resume,
                  "continue the run in this directory (from its checkpoint, or from run.json "
                  "when it was stopped before its first checkpoint)");
  cmd->add_flag("--force", args->force,
                "replace the run already in the --out folder (its checkpoint, curve, params and "
                "run.json)");
  add_integer(cmd, "--batch-size", r.batch_size, "episodes per gradient step (default: Table 2)");
  add_number(cmd, "--gamma", r.gamma, "discount (default: Table 2)");
  add_number(cmd, "--final-beta", r.final_beta,
             "final inverse temperature of the linear annealing from 1 (default: Table 2)");
  cmd->add_option_function<std::string>(
         "--baseline", [args](const std::string& v) { args->request.baseline = v == "on"; },
         "value-function baseline on or off (default: Table 3)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("--standardize-returns", r.standardize_returns,
                "standardise each episode's returns (TFQ tutorial)");
  cmd->add_option("--lr", args->learning_rates,
                  "learning rates per group, e.g. phi=0.01,w=0.1,lambda=0.1 (default: Table 2)")
      ->delimiter(',')
      ->type_name("GROUP=RATE,...")
      ->check(CLI::Validator(
          [](std::string& item) -> std::string {
            const auto eq = item.find('=');
            std::string rate = eq == std::string::npos ? "" : item.substr(eq + 1);
            if (eq == std::string::npos || eq == 0 || !finite_number()(rate).empty())
              return "'" + item + "' is not group=rate with a finite rate";
            return {};
          },
          "", "group=rate"));
  add_integer(cmd, "--threads", args->threads,
              fmt::format("worker threads for the episodes of a batch, at most {} (results do "
                          "not depend on it)",
                          max_threads))
      ->capture_default_str()
      ->check(bounded(1, max_threads));
  add_integer(cmd, "--checkpoint-every", r.checkpoint_every_batches,
              "write a checkpoint every K batches")
      ->capture_default_str();
  cmd->add_option("--reward", r.reward, "MountainCar-v0 reward: height (the paper's) or standard")
      ->default_str(rl::default_mountain_car_reward);
  add_integer(cmd, "--max-steps", r.max_steps,
              "override the environment's time limit (default: its standard one)");
  add_integer(cmd, "--pqc-seed", r.pqc_seed,
              "SL-PQC/Cliffwalk-PQC: seed of the environment-generating PQC")
      ->capture_default_str();
  add_number(cmd, "--margin", r.margin, "SL-PQC/Cliffwalk-PQC: label margin")->default_str("0.1");
  add_integer(cmd, "--hidden", r.hidden,
              fmt::format("dnn: hidden layer widths, each at most {}, at most {} layers",
                          policies::max_hidden_width, policies::max_hidden_layers))
      ->default_str("16,16,16,16")
      ->check(bounded(1, policies::max_hidden_width, "the widest layer accepted"));
  cmd->add_option("--activation", r.activation, "dnn: relu or tanh")->capture_default_str();
  cmd->add_option("--obs-scale", args->obs_scale,
                  "divide observations componentwise by these, or none (default: the paper's "
                  "scaling)")
      ->delimiter(',')
      ->type_name("A,B,...|none")
      ->check(CLI::Validator(
          [](std::string& item) { return item == "none" ? std::string() : finite_number()(item); },
          "", "scale"));
  cmd->add_flag("--amsgrad", r.amsgrad, "use AMSGrad");
  cmd->add_flag("--fixed-lambda", r.fixed_lambda,
                "PQC: keep the encoding weights lambda at their initial value 1, untrained "
                "(Sec. 3.2 and Fig. 6 of the paper: trainable vs fixed lambda)");
  cmd->add_flag("--fixed-weights", r.fixed_weights,
                "SOFTMAX-PQC: keep the observable weights w at their initial value 1, untrained "
                "(Sec. 3.2; on Acrobot-v1 --model softmax then measures [Z0, Z0Z1, Z1], "
                "preset acrobot-softmax-fixed-w)");
  add_integer(cmd, "--shots", r.shots,
              fmt::format("PQC: estimate pi and its gradient from R measurements of every "
                          "circuit (1 <= R <= {}; the gradient by parameter shift, each shifted "
                          "circuit measured R times; default: exact expectations)",
                          rl::max_shots))
      ->check(bounded(1, rl::max_shots, "0 would be exact: drop --shots"));
  cmd->add_option_function<std::string>(
         "--gradient",
         [args](const std::string& v) { args->request.gradient = rl::parse_gradient_method(v); },
         "PQC: adjoint (exact, the default without --shots/--noise) or parameter-shift (the "
         "default, and the only method, with --shots or --noise)")
      ->check(CLI::IsMember({"adjoint", "parameter-shift"}));
  cmd->add_option_function<std::string>(
         "--simulator",
         [args](const std::string& v) {
           args->request.simulation = policies::parse_circuit_simulation(v);
         },
         fmt::format("PQC: op-by-op (the default: the same bits everywhere) or fused (the "
                     "Euler pass from {} qubits, faster; equal to rounding, not bit for bit)",
                     quantum::euler_min_qubits))
      ->check(CLI::IsMember({"op-by-op", "fused"}));
  cmd->add_option("--noise", args->noise,
                  "PQC: noise on every circuit, e.g. depolarizing:0.01 or "
                  "depolarizing1:0.01,amplitude-damping:0.02,readout:0.03, or a JSON file; "
                  "runs the policy on the trajectory simulator (gradient by parameter shift)")
      ->type_name("SPEC|FILE.json");
  add_integer(cmd, "--trajectories", r.trajectories,
              fmt::format("with --noise and no --shots: trajectories averaged per circuit (1..{})",
                          rl::max_trajectories))
      ->default_str("1")
      ->check(bounded(1, rl::max_trajectories));
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  cmd->callback([args, cmd] { run_train(*args, *cmd); });
}

const CommandRegistration registration{40, add_train_commands};

}  // namespace

}  // namespace pqrl::cli
