#include "pqrl/learners/rl/evaluation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "pqrl/core/random.hpp"

namespace pqrl::learners::rl {

PolicyEvaluation evaluate_policy(const envs::Env& env, const Policy& policy,
                                 const Eigen::VectorXd& observation_scale, long episodes,
                                 std::uint64_t seed, int max_episode_steps) {
  if (episodes < 1 || episodes > max_eval_episodes) {
    throw std::invalid_argument(
        fmt::format("evaluation: episodes {} outside [1, {}]", episodes, max_eval_episodes));
  }
  if (max_episode_steps < 1) {
    throw std::invalid_argument(
        fmt::format("evaluation: max_episode_steps {} < 1", max_episode_steps));
  }
  const auto dim = env.observation_space().dim();
  const bool scaled = observation_scale.size() != 0;
  if (scaled && observation_scale.size() != dim) {
    throw std::invalid_argument(fmt::format(
        "evaluation: the observation scale has {} entries, the observations {} components",
        observation_scale.size(), dim));
  }
  const std::unique_ptr<envs::Env> copy = env.clone();
  const std::unique_ptr<Policy> pi = policy.clone();
  const std::uint64_t env_seeds = derive_seed(seed, 1), action_seeds = derive_seed(seed, 2);
  PolicyEvaluation result;
  result.returns.reserve(static_cast<std::size_t>(episodes));
  Eigen::VectorXd probabilities;
  for (long i = 0; i < episodes; ++i) {
    const auto stream = static_cast<std::uint64_t>(i);
    Rng rng(derive_seed(action_seeds, stream));
    Eigen::VectorXd obs = copy->reset(derive_seed(env_seeds, stream));
    double total = 0.0;
    bool done = false;
    for (int t = 0; t < max_episode_steps && !done; ++t) {
      const Eigen::VectorXd s =
          scaled ? Eigen::VectorXd(obs.cwiseQuotient(observation_scale)) : obs;
      const envs::StepResult step = copy->step(sample_action(*pi, s, rng, probabilities));
      total += step.reward;
      done = step.done();
      obs = step.observation;
    }
    if (!done) ++result.truncated_by_cap;
    result.returns.push_back(total);
  }
  double sum = 0.0;
  for (double r : result.returns) sum += r;
  result.mean = sum / static_cast<double>(episodes);
  if (episodes > 1) {
    double squares = 0.0;
    for (double r : result.returns) squares += (r - result.mean) * (r - result.mean);
    result.stddev = std::sqrt(squares / static_cast<double>(episodes - 1));
  }
  result.half_width = 1.96 * result.stddev / std::sqrt(static_cast<double>(episodes));
  return result;
}

}  // namespace pqrl::learners::rl
