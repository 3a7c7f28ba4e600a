// env command group: list the registered environments (real-vector and DLP), replay
// actions from a given state (real-vector) or from a seeded reset (DLP).
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "examples/pqrl/cli.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/rl/run_spec.hpp"

namespace pqrl::cli {

namespace {

struct EnvFlags {
  std::string reward = learners::rl::default_mountain_car_reward;
  std::optional<int> max_steps;
  int channels = learners::rl::default_radio_channels;
  int max_collisions = 0;
  double margin = 0.1;
  std::uint64_t pqc_seed = 0;
  int path_length = 20;
  long bits = envs::EnvOptions{}.bits;
  std::string prime;
  std::optional<double> gamma;
  double delta = envs::EnvOptions{}.delta;
  int horizon = envs::EnvOptions{}.horizon;
  int k = envs::EnvOptions{}.k;

  envs::EnvOptions options() const {
    envs::EnvOptions o;
    o.mountain_car_reward = envs::parse_mountain_car_reward(reward);
    o.max_steps = max_steps;
    o.num_channels = channels;
    o.max_collisions = max_collisions;
    o.margin = margin;
    o.pqc_seed = pqc_seed;
    o.path_length = path_length;
    o.bits = bits;
    if (!prime.empty()) o.prime = envs::parse_prime_family(prime);
    o.gamma = gamma;
    o.delta = delta;
    o.horizon = horizon;
    o.k = k;
    return o;
  }
};

void add_env_flags(CLI::App* command, EnvFlags& flags) {
  command
      ->add_option("--reward", flags.reward,
                   "MountainCar-v0 reward: height (the paper's, -1 + height) or standard (-1)")
      ->capture_default_str();
  add_integer(command, "--max-steps", flags.max_steps,
              "time limit (default: the environment's standard one)");
  add_integer(command, "--channels,--qubits", flags.channels,
              "CognitiveRadio: number of channels n = qubits")
      ->capture_default_str();
  add_integer(command, "--max-collisions", flags.max_collisions,
              "CognitiveRadio: end after this many collisions (0: never)")
      ->capture_default_str();
  add_number(command, "--margin", flags.margin,
             "SL-PQC / Cliffwalk-PQC: margin of the shown states")
      ->capture_default_str();
  add_integer(command, "--pqc-seed", flags.pqc_seed,
              "SL-PQC / Cliffwalk-PQC: seed of the generating PQC")
      ->capture_default_str();
  add_integer(command, "--path-length", flags.path_length, "Cliffwalk-PQC: states on the path")
      ->capture_default_str();
  add_integer(command, "--bits", flags.bits, "DLP environments: bit length of p")
      ->capture_default_str();
  command->add_option("--prime", flags.prime,
                      "DLP environments: prime family safe, smooth or any (default: safe, "
                      "Cliffwalk-DLP-v0 smooth)");
  add_number(command, "--gamma", flags.gamma,
             "DLP environments: discount (Deterministic-DLP-v0: test reward gamma^-k)");
  add_number(command, "--delta", flags.delta, "Cliffwalk-DLP-v0: slip probability")
      ->capture_default_str();
  add_integer(command, "--horizon", flags.horizon, "SL-DLP-v0: episode length H")
      ->capture_default_str();
  add_integer(command, "--k", flags.k, "Deterministic-DLP-v0: training states on the chain")
      ->capture_default_str();
}

bool is_dlp_id(const std::string& id) {
  for (const auto& dlp_id : envs::dlp_env_ids()) {
    if (id == dlp_id) return true;
  }
  return false;
}

// One DLP observation as JSON: x in decimal (any size), the label only where shown.
nlohmann::ordered_json dlp_line(std::size_t t, const envs::DlpObservation& observation) {
  nlohmann::ordered_json line = {{"t", t}, {"x", dlp::to_string(observation.x)}};
  if (observation.label != 0) line["label"] = observation.label;
  return line;
}

void replay_dlp(const std::string& id, std::optional<std::uint64_t> seed,
                const std::vector<long long>& actions, const envs::EnvOptions& options_in) {
  envs::EnvOptions options = options_in;
  options.instance_seed = seed.value_or(0);
  auto environment = envs::make_dlp(id, options);
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] < 0 || actions[i] >= environment->num_actions()) {
      throw std::out_of_range(fmt::format("--actions: action {} (item {}) outside [0, {}) for {}",
                                          actions[i], i, environment->num_actions(), id));
    }
  }
  std::cout << dlp_line(0, environment->reset(options.instance_seed)).dump() << '\n';
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const auto result = environment->step(static_cast<int>(actions[t]));
    nlohmann::ordered_json line = dlp_line(t + 1, result.observation);
    line["reward"] = result.reward;
    line["terminated"] = result.terminated;
    line["truncated"] = result.truncated;
    std::cout << line.dump() << '\n';
    if (result.done()) break;
  }
}

nlohmann::ordered_json to_json(const Eigen::VectorXd& v) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (double x : v) array.push_back(x);
  return array;
}

void add_env_commands(CLI::App& app) {
  auto* env = app.add_subcommand("env", "Environments: list them, replay actions from a state");
  env->require_subcommand(1);

  auto* list = env->add_subcommand(
      "list",
      "Print the environment ids, one per line; DLP environments follow with their options "
      "(name=default)");
  auto list_json = std::make_shared<bool>(false);
  list->add_flag("--json", *list_json,
                 "print one JSON object: \"envs\" (each id's dimensions and time limit) and "
                 "\"dlp_envs\" (each id's kind and options with their defaults)");
  list->callback([list_json] {
    if (!*list_json) {
      for (const auto& id : envs::env_ids()) std::cout << id << '\n';
      for (const auto& id : envs::dlp_env_ids()) {
        std::cout << id;
        for (const auto& option : envs::dlp_env_options(id))
          std::cout << ' ' << option.name << '=' << option.default_value;
        std::cout << '\n';
      }
      return;
    }
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& id : envs::env_ids()) {
      const auto made = envs::make(id);
      entries.push_back({{"id", id},
                         {"obs_dim", made->observation_space().dim()},
                         {"num_actions", made->num_actions()},
                         {"max_steps", envs::standard_time_limit(id)}});
    }
    nlohmann::json dlp_entries = nlohmann::json::array();
    for (const auto& id : envs::dlp_env_ids()) {
      nlohmann::ordered_json options = nlohmann::ordered_json::object();
      for (const auto& option : envs::dlp_env_options(id)) {
        options[option.name] = option.numeric ? nlohmann::ordered_json::parse(option.default_value)
                                              : nlohmann::ordered_json(option.default_value);
      }
      dlp_entries.push_back({{"id", id},
                             {"kind", envs::dlp_kind_name(envs::parse_dlp_kind(id))},
                             {"num_actions", 2},
                             {"options", options}});
    }
    print_json({{"envs", entries}, {"dlp_envs", dlp_entries}});
  });

  auto* replay = env->add_subcommand(
      "replay",
      "Set the state, apply the actions, print one JSON object per step: {\"t\": action "
      "index from 0, \"obs\", \"state\" (after the step), \"reward\", \"terminated\", "
      "\"truncated\"}; stops after the step that ends the episode. DLP environments start "
      "from reset(--seed) of the instance of --seed: first {\"t\": 0, \"x\"[, \"label\"]} "
      "after the reset, then {\"t\": 1.., \"x\"[, \"label\"], \"reward\", \"terminated\", "
      "\"truncated\"} per action (x in decimal, label only where shown)");
  struct ReplayArgs {
    std::string id;
    std::vector<double> state;
    std::vector<long long> actions;
    std::optional<std::uint64_t> seed;
    EnvFlags flags;
  };
  auto args = std::make_shared<ReplayArgs>();
  replay->add_option("--env", args->id, "environment id (see pqrl env list)")->required();
  add_number(replay, "--state", args->state,
             "comma-separated float64 state v0,v1,... (write --state=-0.5,0 for a leading minus)");
  add_integer(replay, "--seed", args->seed,
              "without --state: start from reset(seed); DLP environments: also the instance "
              "seed (default 0)");
  add_integer(replay, "--actions", args->actions, "comma-separated actions a0,a1,...")->required();
  add_env_flags(replay, args->flags);
  replay->callback([args] {
    const auto& raw_actions = args->actions;
    if (is_dlp_id(args->id)) {
      if (!args->state.empty()) {
        throw UsageError(fmt::format(
            "env replay: {} starts from a seeded reset (--seed), not from --state", args->id));
      }
      replay_dlp(args->id, args->seed, raw_actions, args->flags.options());
      return;
    }
    auto environment = envs::make(args->id, args->flags.options());
    std::vector<int> actions;
    for (std::size_t i = 0; i < raw_actions.size(); ++i) {
      if (raw_actions[i] < 0 || raw_actions[i] >= environment->num_actions()) {
        throw std::out_of_range(fmt::format("--actions: action {} (item {}) outside [0, {}) for {}",
                                            raw_actions[i], i, environment->num_actions(),
                                            args->id));
      }
      actions.push_back(static_cast<int>(raw_actions[i]));
    }
    if (!args->state.empty()) {
      const auto& values = args->state;
      require_finite(values, "--state");
      environment->set_state(Eigen::Map<const Eigen::VectorXd>(
          values.data(), static_cast<Eigen::Index>(values.size())));
    } else if (args->seed) {
      environment->reset(*args->seed);
    } else {
      throw UsageError("env replay: give --state (or --seed to start from a reset)");
    }
    for (std::size_t t = 0; t < actions.size(); ++t) {
      const auto result = environment->step(actions[t]);
      // In the documented key order (ordered_json), one compact line per step.
      const nlohmann::ordered_json line = {{"t", t},
                                           {"obs", to_json(result.observation)},
                                           {"state", to_json(environment->state())},
                                           {"reward", result.reward},
                                           {"terminated", result.terminated},
                                           {"truncated", result.truncated}};
      std::cout << line.dump() << '\n';
      if (result.done()) break;
    }
  });
}

const CommandRegistration registration{30, add_env_commands};

}  // namespace

}  // namespace pqrl::cli
