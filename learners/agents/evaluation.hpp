#pragma once
/// \file
/// Evaluation of a trained agent in a DLP environment, from the environment itself:
/// a Monte-Carlo estimate of V(s0) (discounted return from the environment's own
/// initial-state distribution) with a 95% confidence interval, and the agent's
/// accuracy as the rewards reveal it (SL-DLP: every step; Cliffwalk-DLP: the first
/// step of each episode, whose state is uniform; Deterministic-DLP: the test
/// state). For Cliffwalk-DLP at small p, correct_probabilities gives π(f*(i)|i) over
/// the whole cliff for the exact value of Eq. (11) (envs::cliffwalk_exact_values).

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"
#include "pqrl/learners/agents/agent.hpp"

namespace pqrl::learners::agents {

/// A sample mean with the half-width of its 95% confidence interval.
struct MeanCi {
  double mean = 0.0;
  /// 1.96 · standard error (normal approximation), or the Wilson half-width for proportions.
  double half_width = 0.0;
  /// Lower and upper ends of the interval (Wilson intervals need not be symmetric).
  double low = 0.0;
  double high = 0.0;
  std::uint64_t samples = 0;
};

/// Mean and normal-approximation 95% interval (1.96 · s/√n, unbiased s); n ≥ 1,
/// else std::invalid_argument. With n = 1 the half-width is 0.
MeanCi mean_ci95(const std::vector<double>& samples);

/// Proportion `successes / trials` with its 95% Wilson score interval; trials ≥ 1
/// and successes ≤ trials, else std::invalid_argument.
MeanCi wilson_ci95(std::uint64_t successes, std::uint64_t trials);

/// How evaluate_agent runs its episodes.
struct EvaluationConfig {
  /// Monte-Carlo episodes (≥ 1).
  std::uint64_t episodes = 1000;
  /// Steps after which an episode is cut (Cliffwalk's infinite horizon: γ^max_steps
  /// bounds the truncation error of the discounted return).
  std::uint64_t max_steps = 200;
};

/// Monte-Carlo evaluation of `agent` in `env`.
struct Evaluation {
  /// Discounted return per episode: mean and 95% interval.
  MeanCi value;
  /// Fraction of correctly labelled states (see the file comment), Wilson interval;
  /// nullopt when no state was judged.
  std::optional<MeanCi> accuracy;
  /// Per-episode discounted returns, in order (Deterministic-DLP's per-instance values).
  std::vector<double> returns;
  /// π(correct action | state) at every judged state, in order, where the agent
  /// states its policy there (probability_plus_one); empty if it did not at some state.
  /// In Deterministic-DLP this is each instance's exact value π(f*(x_k)|T, x_k).
  std::vector<double> judged_correct_probability;
};

/// Runs `config.episodes` episodes: begin_episode(), reset (the first with a seed
/// drawn from `rng`, then continuing the environment's stream), act until the episode
/// ends or max_steps. Throws std::invalid_argument when episodes == 0.
/// Common random numbers: with `episode_seed`, episode e starts with
/// env.reset(derive_seed(*episode_seed, e)) instead, so every agent evaluated with the
/// same seed meets the same start states (SL-DLP: every state; Cliffwalk-DLP: every
/// episode's start and the environment's own draws from it; Deterministic-DLP: the same
/// instance (T, x_k)), and `rng` drives the agent alone.
Evaluation evaluate_agent(Agent& agent, envs::DlpEnv& env, const EvaluationConfig& config, Rng& rng,
                          std::optional<std::uint64_t> episode_seed = std::nullopt);

/// π(f*(x)|x) for every state x = 1 … p−1 of Z_p^* (p < 2^31): `label(x)` is the
/// ground truth (the experimenter's, from the concept), `agent` must state
/// probability_plus_one (else std::invalid_argument naming the agent).
std::vector<double> correct_probabilities(Agent& agent, std::uint64_t p,
                                          const std::function<int(std::uint64_t)>& label);

}  // namespace pqrl::learners::agents
