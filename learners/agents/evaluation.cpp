#include "learners/agents/evaluation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::learners::agents {

MeanCi mean_ci95(const std::vector<double>& samples) {
  if (samples.empty()) throw std::invalid_argument("learners::agents::mean_ci95: no samples");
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
        fmt::format("learners::agents::wilson_ci95: {} successes in {} trials", successes, trials));
  }
  const double z = 1.96;
  const double n = static_cast<double>(trials);
  const double phat = static_cast<double>(successes) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (phat + z * z / (2.0 * n)) / denom;
  const double spread = z * std::sqrt(phat * (1.0 - phat) / n + z * z / (4.0 * n * n)) / denom;
  const double low = std::max(0.0, centre - spread);
  const double high = std::min(1.0, centre + spread);
  return {phat, (high - low) / 2.0, low, high, trials};
}

Evaluation evaluate_agent(Agent& agent, envs::DlpEnv& env, const EvaluationConfig& config, Rng& rng) {
  if (config.episodes == 0) throw std::invalid_argument("learners::agents::evaluate_agent: episodes = 0");
  const EnvKind kind = env_kind(env);
  const double gamma = env.gamma();
  Evaluation evaluation;
  evaluation.returns.reserve(config.episodes);
  std::uint64_t judged = 0;
  std::uint64_t correct = 0;
  bool policy_stated = true;
  for (std::uint64_t episode = 0; episode < config.episodes; ++episode) {
    agent.begin_episode();
    envs::DlpObservation observation = episode == 0 ? env.reset(rng()) : env.reset();
    double ret = 0.0;
    double discount = 1.0;
    for (std::uint64_t t = 0; t < config.max_steps; ++t) {
      // Which states' labels measure the accuracy: SL every state (i.i.d. uniform),
      // Cliffwalk only the uniform initial state, Deterministic the test state.
      const bool judge = observation.x != 0 && observation.label == 0 && (kind != EnvKind::cliffwalk || t == 0);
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
        const int label = *label_from_reward(kind, action, result.reward, false);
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

std::vector<double> cliffwalk_exact_values(const std::vector<double>& correct, double gamma, double delta) {
  const char* who = "learners::agents::cliffwalk_exact_values";
  if (correct.empty()) throw std::invalid_argument(fmt::format("{}: no states", who));
  if (!(gamma >= 0.0 && gamma < 1.0)) throw std::invalid_argument(fmt::format("{}: gamma {} outside [0, 1)", who, gamma));
  if (!(delta >= 0.0 && delta <= 1.0)) throw std::invalid_argument(fmt::format("{}: delta {} outside [0, 1]", who, delta));
  for (std::size_t i = 0; i < correct.size(); ++i) {
    if (!(correct[i] >= 0.0 && correct[i] <= 1.0)) {
      throw std::invalid_argument(fmt::format("{}: probability {} of state {} outside [0, 1]", who, correct[i], i + 1));
    }
  }
  // Eq. (11): V_i = a_i V_{i+1} + c_i m + b_i with m = mean V, indices cyclic.
  // Write every V_i = A_i + B_i m. Around the cycle V_1 = P V_1 + Σ_j w_j e_j with
  // w_j = Π_{i<j} a_i, P = Π a_i ≤ γ^N < 1, e_j = c_j m + b_j; then walk back.
  const std::size_t n = correct.size();
  std::vector<double> a(n), c(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = correct[i] * gamma * (1.0 - delta);
    c[i] = correct[i] * gamma * delta;
    b[i] = -(1.0 - correct[i]);
  }
  double weight = 1.0, sum_a = 0.0, sum_b = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    sum_a += weight * b[j];
    sum_b += weight * c[j];
    weight *= a[j];
  }
  const double one_minus_p = 1.0 - weight;
  std::vector<double> big_a(n), big_b(n);
  big_a[0] = sum_a / one_minus_p;
  big_b[0] = sum_b / one_minus_p;
  double next_a = big_a[0], next_b = big_b[0];  // V_{i+1} for i = n-1 is V_1
  for (std::size_t i = n; i-- > 1;) {
    big_a[i] = a[i] * next_a + b[i];
    big_b[i] = a[i] * next_b + c[i];
    next_a = big_a[i];
    next_b = big_b[i];
  }
  double mean_a = 0.0, mean_b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_a += big_a[i];
    mean_b += big_b[i];
  }
  mean_a /= static_cast<double>(n);
  mean_b /= static_cast<double>(n);
  const double m = mean_a / (1.0 - mean_b);
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = big_a[i] + big_b[i] * m;
  return values;
}

double cliffwalk_exact_value(const std::vector<double>& correct, double gamma, double delta) {
  const auto values = cliffwalk_exact_values(correct, gamma, delta);
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

std::vector<double> correct_probabilities(Agent& agent, std::uint64_t p,
                                          const std::function<int(std::uint64_t)>& label) {
  if (p < 3 || p >= (std::uint64_t{1} << 31)) {
    throw std::invalid_argument(fmt::format("learners::agents::correct_probabilities: p = {} outside [3, 2^31)", p));
  }
  std::vector<double> correct(p - 1);
  for (std::uint64_t x = 1; x < p; ++x) {
    const auto plus = agent.probability_plus_one({dlp::from_u64(x), 0});
    if (!plus) {
      throw std::invalid_argument(fmt::format(
          "learners::agents::correct_probabilities: agent '{}' does not state its policy", agent.name()));
    }
    correct[x - 1] = label(x) > 0 ? *plus : 1.0 - *plus;
  }
  return correct;
}

}  // namespace pqrl::learners::agents
