// train command group: `pqrl train` runs REINFORCE (learners/rl) on an environment of
// envs/registry.hpp with a PQC preset, a PQC model file, or a DNN policy, with the
// hyperparameters of the paper's Tables 2-3 as defaults for each environment.
//
// A run is fully described by one JSON object ("run": environment options, model,
// trainer configuration, seeds), resolved from the command line once and stored in
// run.json and in every checkpoint, so `--resume DIR` rebuilds exactly the same run.
#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "examples/pqrl/cli.hpp"
#include "pqrl/core/atomic_file.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::cli {

namespace {

namespace fs = std::filesystem;
namespace policies = learners::policies;
namespace rl = learners::rl;

/// Table 2-3 row of one environment: presets, learning rates [φ, w, λ], γ, final β,
/// batch size, baseline; plus our input scaling (see learners/rl/README.md).
struct EnvDefaults {
  std::string id;
  std::string softmax_preset;
  std::string raw_preset;  // empty: no RAW-PQC row in the paper
  double lr_phi, lr_w, lr_lambda;
  double gamma;
  double final_beta;
  int batch_size;
  bool baseline;
  std::vector<double> observation_scale;  // empty: none
};

const std::vector<EnvDefaults>& env_defaults() {
  constexpr double pi = std::numbers::pi;
  static const std::vector<EnvDefaults> table = {
      {"CartPole-v1",
       "cartpole-softmax",
       "cartpole-raw",
       0.01,
       0.1,
       0.1,
       1.0,
       1.0,
       10,
       false,
       {2.4, 2.5, 0.21, 2.5}},
      {"MountainCar-v0",
       "mountaincar-softmax",
       "mountaincar-raw",
       0.01,
       0.1,
       0.01,
       1.0,
       1.5,
       10,
       true,
       {1.2, 0.07}},
      {"Acrobot-v1",
       "acrobot-softmax",
       "acrobot-raw",
       0.01,
       0.1,
       0.1,
       1.0,
       1.0,
       10,
       true,
       {1, 1, 1, 1, 4 * pi, 9 * pi}},
      {"SL-PQC", "sl-pqc-softmax", "", 0.01, 0.1, 0.01, 0.9, 1.0, 10, false, {}},
      {"Cliffwalk-PQC", "cliffwalk-pqc-softmax", "", 0.01, 0.1, 0.1, 0.9, 1.0, 10, false, {}},
      {"CognitiveRadio", "cognitive-radio-softmax", "", 0.01, 0.1, 0.1, 0.9, 1.0, 1, false, {}},
  };
  return table;
}

const EnvDefaults& defaults_for(const std::string& id) {
  for (const auto& d : env_defaults()) {
    if (d.id == id) return d;
  }
  std::string ids;
  for (const auto& d : env_defaults()) ids += (ids.empty() ? "" : ", ") + d.id;
  throw UsageError(fmt::format("train: unknown environment '{}' (one of {})", id, ids));
}

/// Everything the command line may set; unset optionals take the environment's defaults.
struct TrainArgs {
  std::string env;
  std::string model;
  int depth = 0;
  int qubits = 0;
  long episodes = 1000;
  std::uint64_t seed = 0;
  std::string out;
  std::string resume;
  std::optional<int> batch_size;
  std::optional<double> gamma;
  std::optional<double> final_beta;
  std::string baseline;  // "", "on", "off"
  bool standardize_returns = false;
  std::string learning_rates;  // "group=rate,…"
  int threads = 1;
  int checkpoint_every = 10;
  std::string reward;  // MountainCar: "standard" or "height"
  std::optional<int> max_steps;
  std::uint64_t pqc_seed = 0;
  std::optional<double> margin;
  std::string hidden = "16,16,16,16";
  std::string activation = "relu";
  std::string obs_scale;  // "", "none", or a list
  bool amsgrad = false;
  bool json = false;
  bool quiet = false;
  long kill_after_batches = 0;
};

std::map<std::string, double> parse_rates(const std::string& text) {
  std::map<std::string, double> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(fmt::format("train: --lr item '{}' is not group=rate", item));
    }
    const std::vector<double> rate =
        parse_double_list(item.substr(eq + 1), "--lr " + item.substr(0, eq));
    if (rate.size() != 1)
      throw UsageError(fmt::format("train: --lr item '{}' is not group=rate", item));
    out[item.substr(0, eq)] = rate[0];
    start = end + 1;
  }
  return out;
}

/// Resolves the command line into the run description (see the file comment).
nlohmann::json resolve_run(const TrainArgs& a) {
  const EnvDefaults& d = defaults_for(a.env);
  nlohmann::json env_options = {{"id", a.env}};
  if (a.env == "MountainCar-v0") {
    const std::string reward = a.reward.empty() ? "height" : a.reward;
    envs::parse_mountain_car_reward(reward);  // validates
    env_options["reward"] = reward;
  } else if (!a.reward.empty()) {
    throw UsageError(fmt::format("train: --reward applies to MountainCar-v0 only, not {}", a.env));
  }
  if (a.max_steps) env_options["max_steps"] = *a.max_steps;
  if (a.env == "SL-PQC" || a.env == "Cliffwalk-PQC") {
    env_options["pqc_seed"] = a.pqc_seed;
    if (a.margin) env_options["margin"] = *a.margin;
  }

  nlohmann::json model;
  std::map<std::string, double> rates;
  double default_rate = 0.01;
  bool has_beta = true;
  if (a.model == "dnn") {
    std::vector<int> hidden;
    for (long long h : parse_int_list(a.hidden, "--hidden")) hidden.push_back(static_cast<int>(h));
    policies::parse_activation(a.activation);
    model = {{"type", "dnn"}, {"hidden", hidden}, {"activation", a.activation}};
    rates = {{"weights", 0.01}};
  } else {
    std::string preset;
    if (a.model == "softmax") {
      preset = d.softmax_preset;
    } else if (a.model == "raw") {
      if (d.raw_preset.empty())
        throw UsageError(fmt::format("train: the paper has no RAW-PQC preset for {}", a.env));
      preset = d.raw_preset;
    } else {
      for (const auto& name : policies::preset_names()) {
        if (name == a.model) preset = name;
      }
    }
    int qubits = a.qubits;
    if (a.env == "CognitiveRadio" && qubits == 0) qubits = 2;
    policies::PqcModel pqc;
    if (!preset.empty()) {
      pqc =
          policies::preset_model(preset, a.depth, preset == "cognitive-radio-softmax" ? qubits : 0);
    } else if (fs::exists(a.model)) {
      if (a.depth != 0) throw UsageError("train: --depth applies to presets, not to a model file");
      pqc = policies::model_from_json(nlohmann::json::parse(pqrl::read_file(a.model)));
    } else {
      std::string names = "dnn, softmax, raw";
      for (const auto& name : policies::preset_names()) names += ", " + name;
      throw UsageError(fmt::format("train: --model '{}' is neither a preset ({}) nor a model file",
                                   a.model, names));
    }
    has_beta = pqc.kind == policies::PolicyKind::softmax;
    model = {{"type", "pqc"},
             {"preset", preset.empty() ? nlohmann::json(nullptr) : nlohmann::json(preset)},
             {"model", policies::to_json(pqc)}};
    // Table 2 gives [α_φ, α_w, α_λ]; trainable entangling angles θ share α_φ (our reading).
    const auto groups = policies::parameter_groups(policies::layout_of(pqc));
    for (const auto& g : groups) {
      if (g.name == "phi" || g.name == "theta") rates[g.name] = d.lr_phi;
      if (g.name == "lambda") rates[g.name] = d.lr_lambda;
      if (g.name == "w") rates[g.name] = d.lr_w;
    }
  }
  if (a.env == "CognitiveRadio") {
    int n = a.qubits == 0 ? 2 : a.qubits;
    env_options["channels"] = n;
  } else if (a.qubits != 0) {
    throw UsageError(fmt::format("train: --qubits applies to CognitiveRadio only, not {}", a.env));
  }
  for (const auto& [group, rate] : parse_rates(a.learning_rates)) rates[group] = rate;

  rl::TrainerConfig config;
  config.episodes = a.episodes;
  config.batch_size = a.batch_size.value_or(d.batch_size);
  config.gamma = a.gamma.value_or(d.gamma);
  config.final_beta = has_beta ? a.final_beta.value_or(d.final_beta) : 1.0;
  if (a.baseline.empty()) {
    config.baseline = d.baseline;
  } else if (a.baseline == "on" || a.baseline == "off") {
    config.baseline = a.baseline == "on";
  } else {
    throw UsageError(fmt::format("train: --baseline '{}' must be on or off", a.baseline));
  }
  config.standardize_returns = a.standardize_returns;
  config.default_learning_rate = default_rate;
  config.learning_rates = rates;
  config.adam.amsgrad = a.amsgrad;
  std::vector<double> scale = d.observation_scale;
  if (a.obs_scale == "none") {
    scale.clear();
  } else if (!a.obs_scale.empty()) {
    scale = parse_double_list(a.obs_scale, "--obs-scale");
  }
  config.observation_scale =
      Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size()));
  // Child seeds of the run's seed: 0 initialises the policy, 1 drives the trainer.
  config.seed = derive_seed(a.seed, 1);
  rl::validate(config);
  if (a.checkpoint_every < 1)
    throw UsageError(
        fmt::format("train: --checkpoint-every {} must be at least 1", a.checkpoint_every));

  return {{"format", "pqrl-train-run-1"},
          {"env", env_options},
          {"model", model},
          {"trainer", rl::to_json(config)},
          {"seeds", {{"seed", a.seed}, {"init", derive_seed(a.seed, 0)}, {"trainer", config.seed}}},
          {"checkpoint_every_batches", a.checkpoint_every}};
}

std::unique_ptr<envs::Env> make_env(const nlohmann::json& e) {
  envs::EnvOptions options;
  const std::string id = e.at("id").get<std::string>();
  if (e.contains("reward"))
    options.mountain_car_reward =
        envs::parse_mountain_car_reward(e.at("reward").get<std::string>());
  if (e.contains("max_steps")) options.max_steps = e.at("max_steps").get<int>();
  if (e.contains("pqc_seed")) options.pqc_seed = e.at("pqc_seed").get<std::uint64_t>();
  if (e.contains("margin")) options.margin = e.at("margin").get<double>();
  if (e.contains("channels")) options.num_channels = e.at("channels").get<int>();
  return envs::make(id, options);
}

std::unique_ptr<learners::Policy> make_policy(const nlohmann::json& m, const envs::Env& env,
                                              std::uint64_t init_seed) {
  Rng rng(init_seed);
  if (m.at("type") == "dnn") {
    policies::DnnConfig config;
    config.input_dim = env.observation_space().dim();
    config.hidden = m.at("hidden").get<std::vector<int>>();
    config.num_actions = env.num_actions();
    config.activation = policies::parse_activation(m.at("activation").get<std::string>());
    return std::make_unique<policies::DnnPolicy>(config, rng);
  }
  return policies::make_pqc_policy(policies::model_from_json(m.at("model")), rng);
}

nlohmann::json params_json(const nlohmann::json& m, const learners::Policy& policy) {
  if (m.at("type") == "dnn") return {{"weights", pqrl::to_json_array(policy.parameters())}};
  return policies::parameters_to_json(policies::model_from_json(m.at("model")),
                                      policy.parameters());
}

std::string curve_csv(const std::vector<rl::EpisodeRecord>& curve) {
  std::string out = "episode,return,length,mean_last_10,beta,wall_seconds\n";
  for (const auto& r : curve) {
    out += fmt::format("{},{},{},{},{},{}\n", r.episode, r.episode_return, r.length, r.mean_last_10,
                       r.beta, r.wall_seconds);
  }
  return out;
}

void run_train(TrainArgs a, const CLI::App& cmd) {
  nlohmann::json run;
  nlohmann::json checkpoint;
  fs::path out;
  if (!a.resume.empty()) {
    for (const char* flag : {"--env",       "--model",
                             "--depth",     "--qubits",
                             "--episodes",  "--seed",
                             "--out",       "--batch-size",
                             "--gamma",     "--final-beta",
                             "--baseline",  "--standardize-returns",
                             "--lr",        "--checkpoint-every",
                             "--reward",    "--max-steps",
                             "--pqc-seed",  "--margin",
                             "--hidden",    "--activation",
                             "--obs-scale", "--amsgrad"}) {
      if (cmd.count(flag) > 0) {
        throw UsageError(
            fmt::format("train: --resume takes every setting from the checkpoint; drop {}", flag));
      }
    }
    out = a.resume;
    checkpoint = rl::read_checkpoint(out / "checkpoint.json");
    run = checkpoint.at("run");
  } else {
    if (a.env.empty() || a.model.empty())
      throw UsageError("train: --env and --model are required (or --resume DIR)");
    run = resolve_run(a);
    out = a.out.empty() ? fs::path(fmt::format("train-{}-{}-{}", a.env,
                                               fs::path(a.model).stem().string(), a.seed))
                        : fs::path(a.out);
  }

  auto env = make_env(run.at("env"));
  auto policy = make_policy(run.at("model"), *env, run.at("seeds").at("init").get<std::uint64_t>());
  rl::TrainerConfig config = rl::trainer_config_from_json(run.at("trainer"));
  if (a.threads < 1)
    throw UsageError(fmt::format("train: --threads {} must be at least 1", a.threads));
  config.threads = a.threads;
  rl::ReinforceTrainer trainer(*env, *policy, config);
  if (!checkpoint.is_null()) {
    trainer.restore(checkpoint);
  } else {
    pqrl::write_file_atomically(out / "run.json", run.dump(2) + "\n");
  }

  const fs::path checkpoint_file = out / "checkpoint.json";
  const int every = run.at("checkpoint_every_batches").get<int>();
  const long start_episodes = trainer.episodes_done();
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0 - std::chrono::seconds(10);
  long batches_here = 0;
  while (!trainer.finished()) {
    const rl::BatchReport report = trainer.train_batch();
    ++batches_here;
    if (trainer.batches_done() % every == 0 || trainer.finished()) {
      pqrl::write_file_atomically(checkpoint_file, trainer.checkpoint_json(run).dump());
      pqrl::write_file_atomically(out / "curve.csv", curve_csv(trainer.curve()));
    }
    const auto now = std::chrono::steady_clock::now();
    if (!a.quiet && (now - last_print >= std::chrono::seconds(1) || trainer.finished())) {
      last_print = now;
      const double seconds = std::chrono::duration<double>(now - t0).count();
      const double rate =
          static_cast<double>(report.episodes_done - start_episodes) / std::max(seconds, 1e-9);
      const double eta =
          static_cast<double>(report.episodes_total - report.episodes_done) / std::max(rate, 1e-9);
      std::cerr << fmt::format(
          "episode {}/{}  mean(last 10) {:.2f}  {:.1f} episodes/s  ETA {:.0f} s\n",
          report.episodes_done, report.episodes_total, report.mean_last_10, rate, eta);
    }
    // Testing aid: die by SIGKILL after this many batches, as an external kill would.
    if (a.kill_after_batches > 0 && batches_here >= a.kill_after_batches && !trainer.finished())
      std::raise(SIGKILL);
  }
  pqrl::write_file_atomically(out / "params.json",
                              params_json(run.at("model"), trainer.policy()).dump(2) + "\n");

  const auto& curve = trainer.curve();
  double best = curve.front().mean_last_10;
  for (const auto& r : curve) best = std::max(best, r.mean_last_10);
  const double wall = curve.back().wall_seconds;
  if (a.json) {
    print_json({{"out", out.string()},
                {"episodes", curve.size()},
                {"final_mean_last_10", curve.back().mean_last_10},
                {"best_mean_last_10", best},
                {"wall_seconds", wall},
                {"num_parameters", trainer.policy().num_parameters()}});
  } else {
    std::cout << fmt::format("{}", curve.back().mean_last_10) << '\n';
  }
}

void add_train_commands(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train",
                                 "REINFORCE on an environment with a PQC preset/model file or a "
                                 "DNN; prints the final mean return of the last 10 episodes");
  cmd->add_option("--env", args->env,
                  "environment id (CartPole-v1, MountainCar-v0, Acrobot-v1, SL-PQC, Cliffwalk-PQC, "
                  "CognitiveRadio)");
  cmd->add_option("--model", args->model,
                  "softmax, raw, dnn, a preset name (pqrl pqc presets) or a model JSON file");
  cmd->add_option("--depth", args->depth,
                  "PQC depth (number of encoding layers; default: the preset's)");
  cmd->add_option("--qubits", args->qubits,
                  "CognitiveRadio: number of channels and qubits n (2..5, default 2)");
  cmd->add_option("--episodes", args->episodes, "number of training episodes (default 1000)");
  cmd->add_option("--seed", args->seed,
                  "seed of the run (policy initialisation and trainer derive from it)");
  cmd->add_option("--out", args->out, "output directory (default train-ENV-MODEL-SEED)");
  cmd->add_option("--resume", args->resume,
                  "continue the run whose checkpoint is in this directory");
  cmd->add_option("--batch-size", args->batch_size,
                  "episodes per gradient step (default: Table 2)");
  cmd->add_option("--gamma", args->gamma, "discount (default: Table 2)");
  cmd->add_option("--final-beta", args->final_beta,
                  "final inverse temperature of the linear annealing from 1 (default: Table 2)");
  cmd->add_option("--baseline", args->baseline,
                  "on or off: value-function baseline (default: Table 3)");
  cmd->add_flag("--standardize-returns", args->standardize_returns,
                "standardise each episode's returns (TFQ tutorial)");
  cmd->add_option("--lr", args->learning_rates,
                  "learning rates per group, e.g. phi=0.01,w=0.1,lambda=0.1 (default: Table 2)");
  cmd->add_option("--threads", args->threads,
                  "worker threads for the episodes of a batch (results do not depend on it)");
  cmd->add_option("--checkpoint-every", args->checkpoint_every,
                  "write a checkpoint every K batches (default 10)");
  cmd->add_option("--reward", args->reward,
                  "MountainCar-v0 reward: height (paper, default) or standard");
  cmd->add_option("--max-steps", args->max_steps, "override the environment's time limit");
  cmd->add_option("--pqc-seed", args->pqc_seed,
                  "SL-PQC/Cliffwalk-PQC: seed of the environment-generating PQC");
  cmd->add_option("--margin", args->margin, "SL-PQC/Cliffwalk-PQC: label margin (default 0.1)");
  cmd->add_option("--hidden", args->hidden, "dnn: hidden layer widths (default 16,16,16,16)");
  cmd->add_option("--activation", args->activation, "dnn: relu or tanh (default relu)");
  cmd->add_option("--obs-scale", args->obs_scale,
                  "divide observations componentwise by these (or none)");
  cmd->add_flag("--amsgrad", args->amsgrad, "use AMSGrad");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  cmd->add_option("--kill-after-batches", args->kill_after_batches,
                  "testing aid: SIGKILL the process after N batches")
      ->group("");
  cmd->callback([args, cmd] { run_train(*args, *cmd); });
}

const CommandRegistration registration{40, add_train_commands};

}  // namespace

}  // namespace pqrl::cli
