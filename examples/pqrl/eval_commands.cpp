// eval command: `pqrl eval --run DIR` evaluates the agent a `pqrl train` run folder holds
// (its last checkpoint: parameters and the β it ended with) on the run's own
// environment with the run's own observation scaling and step cap
// (learners/rl/evaluation.hpp), and prints the mean return with its 95% interval.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "examples/pqrl/cli.hpp"
#include "pqrl/learners/rl/evaluation.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_spec.hpp"

namespace pqrl::cli {

namespace {

namespace fs = std::filesystem;
namespace rl = learners::rl;

struct EvalArgs {
  std::string run;
  long episodes = 100;
  std::uint64_t seed = 0;
  bool json = false;
};

void run_eval(const EvalArgs& a) {
  const fs::path dir = a.run;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw UsageError(fmt::format("eval: --run '{}' is not a directory", dir.string()));
  const fs::path file = dir / "checkpoint.json";
  if (!fs::exists(file, ec)) {
    throw UsageError(fmt::format(
        "eval: '{}' holds no trained agent (no checkpoint.json): not a pqrl train run folder, "
        "or one stopped before its first checkpoint",
        dir.string()));
  }
  const auto checkpoint = read_json_file(file, "checkpoint");
  const rl::RunSpec spec = interpret_file(file, "checkpoint", [&] {
    if (!checkpoint.is_object() || !checkpoint.contains("run"))
      throw std::invalid_argument("not a pqrl train checkpoint (no \"run\")");
    return rl::run_spec_from_json(checkpoint.at("run"));
  });
  auto env = rl::make_env(spec);
  auto initial = rl::make_policy(spec, *env);
  rl::ReinforceTrainer trainer(*env, *initial, spec.trainer);
  interpret_file(file, "checkpoint", [&] {
    trainer.restore(checkpoint);
    return 0;
  });
  // The agent as it ended: its parameters and the β of its last episode.
  auto policy = trainer.policy().clone();
  if (policy->has_beta() && !trainer.curve().empty()) policy->set_beta(trainer.curve().back().beta);
  const auto result = rl::evaluate_policy(*env, *policy, spec.trainer.observation_scale, a.episodes,
                                          a.seed, spec.trainer.max_episode_steps);
  if (a.json) {
    print_json({{"run", dir.string()},
                {"env", spec.env.id},
                {"episodes_trained", trainer.episodes_done()},
                {"episodes", a.episodes},
                {"seed", a.seed},
                {"mean", result.mean},
                {"half_width", result.half_width},
                {"low", result.mean - result.half_width},
                {"high", result.mean + result.half_width},
                {"stddev", result.stddev},
                {"beta", policy->beta()},
                {"truncated_by_cap", result.truncated_by_cap},
                {"returns", result.returns}});
  } else {
    std::cout << fmt::format("{} +- {}", result.mean, result.half_width) << '\n';
  }
}

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval",
      "Evaluate the agent of a pqrl train run folder with the run's own settings (observation "
      "scaling included): prints the mean return and the half-width of its 95% interval");
  cmd->add_option("--run", args->run, "the run folder (pqrl train --out)")->required();
  add_integer(cmd, "--episodes", args->episodes,
              fmt::format("evaluation episodes, at most {}", rl::max_eval_episodes))
      ->capture_default_str()
      ->check(bounded(1, rl::max_eval_episodes));
  add_integer(cmd, "--seed", args->seed, "seed of the evaluation episodes")->capture_default_str();
  cmd->add_flag("--json", args->json, "print one JSON object (with every episode's return)");
  cmd->callback([args] { run_eval(*args); });
}

const CommandRegistration registration{45, add_eval_command};

}  // namespace

}  // namespace pqrl::cli
