#include "pqrl/learners/agents/evaluation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::learners::agents {

MeanCi mean_ci95(const std::vector<double>& samples) {
  if (samples.empty()) throw std::invalid_argument("mean_ci95: no samples");
  const double n = static_cast<double>(samples.size());
  double sum = 0.0;
  for (double x : samples) sum += x;
  const double mean = sum / n;
  double squares = 0.0;
  for (double x : samples) squares += (x - mean) * (x - mean);
  const double half = samples.size() > 1 ? 1.96 * std::sqrt(squares / (n - 1.0) / n) : 0.0;
  return {mean, half, mean - half, mean + half, samples.size()};
}

MeanCi wilson_ci95(std::uint64_t successes, std::uint64_t trials) {
  if (trials == 0 || successes > trials) {
    throw std::invalid_argument(
        fmt::format("wilson_ci95: {} successes in {} trials", successes, trials));
  }
  const double z = 1.96;
  const double n = static_cast<double>(trials);
  const double phat = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (phat + z * z / (2.0 * n)) / denom;
  const double spread = z * std::sqrt(phat * (1.0 - phat) / n + z * z / (4.0 * n * n)) / denom;
  // The interval always holds 0 (no success) or 1 (all successes) exactly.
  const double low = successes == 0 ? 0.0 : std::max(0.0, centre - spread);
  const double high = successes == trials ? 1.0 : std::min(1.0, centre + spread);
  return {phat, (high - low) / 2.0, low, high, trials};
}

Evaluation evaluate_agent(Agent& agent, envs::DlpEnv& env, const EvaluationConfig& config, Rng& rng,
                          std::optional<std::uint64_t> episode_seed) {
  if (config.episodes == 0) throw std::invalid_argument("evaluate_agent: episodes = 0");
  const EnvKind kind = env.kind();
  const double gamma = env.gamma();
  Evaluation evaluation;
  evaluation.returns.reserve(config.episodes);
  std::uint64_t judged = 0;
  std::uint64_t correct = 0;
  bool policy_stated = true;
  for (std::uint64_t episode = 0; episode < config.episodes; ++episode) {
    agent.begin_episode();
    envs::DlpObservation observation = episode_seed ? env.reset(derive_seed(*episode_seed, episode))
                                       : episode == 0 ? env.reset(rng())
                                                      : env.reset();
    double ret = 0.0;
    double discount = 1.0;
    for (std::uint64_t t = 0; t < config.max_steps; ++t) {
      // Which states' labels measure the accuracy: SL every state (i.i.d. uniform),
      // Cliffwalk only the uniform initial state, Deterministic the test state.
      const bool judge =
          observation.x != 0 && observation.label == 0 && (kind != EnvKind::cliffwalk || t == 0);
      std::optional<double> plus;
      if (judge && policy_stated) {
        plus = agent.probability_plus_one(observation);
        policy_stated = plus.has_value();
      }
      const int action = agent.act(observation, rng);
      const envs::DlpStepResult result = env.step(action);
      ret += discount * result.reward;
      discount *= gamma;
      if (judge) {
        const int label = *env.label_from_reward(action, result.reward, false);
        ++judged;
        correct += label == envs::label_of_action(action) ? 1 : 0;
        if (plus) evaluation.judged_correct_probability.push_back(label > 0 ? *plus : 1.0 - *plus);
      }
      observation = result.observation;
      if (result.done()) break;
    }
    evaluation.returns.push_back(ret);
  }
  if (!policy_stated) evaluation.judged_correct_probability.clear();
  evaluation.value = mean_ci95(evaluation.returns);
  if (judged > 0) evaluation.accuracy = wilson_ci95(correct, judged);
  return evaluation;
}

std::vector<double> correct_probabilities(Agent& agent, std::uint64_t p,
                                          const std::function<int(std::uint64_t)>& label) {
  if (p < 3 || p >= (std::uint64_t{1} << 31)) {
    throw std::invalid_argument(fmt::format("correct_probabilities: p = {} outside [3, 2^31)", p));
  }
  std::vector<double> correct(p - 1);
  for (std::uint64_t x = 1; x < p; ++x) {
    const auto plus = agent.probability_plus_one({dlp::from_u64(x), 0});
    if (!plus) {
      throw std::invalid_argument(
          fmt::format("correct_probabilities: agent '{}' does not state its policy", agent.name()));
    }
    correct[x - 1] = label(x) > 0 ? *plus : 1.0 - *plus;
  }
  return correct;
}

}  // namespace pqrl::learners::agents
