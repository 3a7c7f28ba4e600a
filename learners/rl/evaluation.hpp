#pragma once
/// \file
/// Evaluating a trained policy: episodes on the run's own environment with the run's own
/// observation scaling and the β it ended with, actions sampled from π(·|s) as in
/// training (a stochastic policy is what REINFORCE trains and what the paper's curves
/// show), the mean return with its 95% interval.
///
/// Seeds: episode i (0-based) resets the environment with derive_seed(derive_seed(seed,
/// 1), i) and samples its actions from derive_seed(derive_seed(seed, 2), i), so the
/// result depends on the seed and the episode count only.

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

#include "pqrl/envs/env.hpp"
#include "pqrl/learners/policy.hpp"

namespace pqrl::learners::rl {

/// The most episodes evaluate_policy runs (as many as a training run may have).
constexpr long max_eval_episodes = 1'000'000;

/// What evaluate_policy measured.
struct PolicyEvaluation {
  /// Undiscounted return of each episode, in episode order.
  std::vector<double> returns;
  /// Their mean and sample standard deviation (0 for one episode).
  double mean = 0.0;
  double stddev = 0.0;
  /// Half-width of the 95% interval of the mean (normal approximation, 1.96 σ/√K).
  double half_width = 0.0;
  /// Episodes cut at max_episode_steps (counted as they stood).
  long truncated_by_cap = 0;
};

/// Runs `episodes` episodes of `policy` on copies of `env`, the policy seeing
/// s / observation_scale (empty: s) and each episode cut after `max_episode_steps`.
/// Throws std::invalid_argument for episodes outside [1, max_eval_episodes],
/// max_episode_steps < 1, or a scale whose length is not the observation's.
PolicyEvaluation evaluate_policy(const envs::Env& env, const Policy& policy,
                                 const Eigen::VectorXd& observation_scale, long episodes,
                                 std::uint64_t seed, int max_episode_steps);

}  // namespace pqrl::learners::rl
