// env command group: list the registered environments, replay actions from a given state.
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "examples/pqrl/cli.hpp"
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

  envs::EnvOptions options() const {
    envs::EnvOptions o;
    o.mountain_car_reward = envs::parse_mountain_car_reward(reward);
    o.max_steps = max_steps;
    o.num_channels = channels;
    o.max_collisions = max_collisions;
    o.margin = margin;
    o.pqc_seed = pqc_seed;
    o.path_length = path_length;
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
}

nlohmann::ordered_json to_json(const Eigen::VectorXd& v) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (double x : v) array.push_back(x);
  return array;
}

void add_env_commands(CLI::App& app) {
  auto* env = app.add_subcommand("env", "Environments: list them, replay actions from a state");
  env->require_subcommand(1);

  auto* list = env->add_subcommand("list", "Print the environment ids (one per line)");
  auto list_json = std::make_shared<bool>(false);
  list->add_flag("--json", *list_json,
                 "print one JSON object with each id's dimensions and time limit");
  list->callback([list_json] {
    if (!*list_json) {
      for (const auto& id : envs::env_ids()) std::cout << id << '\n';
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
    print_json({{"envs", entries}});
  });

  auto* replay = env->add_subcommand("replay",
                                     "Set the state, apply the actions, print one JSON object per "
                                     "step: {\"t\": action index from 0, \"obs\", "
                                     "\"state\" (after the step), \"reward\", \"terminated\", "
                                     "\"truncated\"}; stops after the step that ends "
                                     "the episode");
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
  add_integer(replay, "--seed", args->seed, "without --state: start from reset(seed)");
  add_integer(replay, "--actions", args->actions, "comma-separated actions a0,a1,...")->required();
  add_env_flags(replay, args->flags);
  replay->callback([args] {
    auto environment = envs::make(args->id, args->flags.options());
    const auto& raw_actions = args->actions;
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
