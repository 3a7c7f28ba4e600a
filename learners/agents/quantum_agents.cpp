#include "pqrl/learners/agents/quantum_agents.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pqrl/learners/agents/collect.hpp"
#include "pqrl/learners/svm/geometry.hpp"

namespace pqrl::learners::agents {

double majority_probability(const std::vector<double>& plus) {
  if (plus.empty()) throw std::invalid_argument("majority_probability: no votes");
  // dist[c] = Pr[c votes are +1 so far].
  std::vector<double> dist(plus.size() + 1, 0.0);
  dist[0] = 1.0;
  for (std::size_t j = 0; j < plus.size(); ++j) {
    for (std::size_t c = j + 1; c-- > 0;) {
      dist[c + 1] += dist[c] * plus[j];
      dist[c] *= 1.0 - plus[j];
    }
  }
  double above = 0.0;
  for (std::size_t c = 0; c < dist.size(); ++c) {
    if (2 * c > plus.size()) above += dist[c];
  }
  return above;
}

QuantumAgent::QuantumAgent(std::unique_ptr<svm::SimulationOracle> oracle, QuantumAgentConfig config)
    : oracle_(std::move(oracle)), config_(config) {
  if (!oracle_) throw std::invalid_argument("quantum agent: no simulation oracle");
  if (config_.train_size == 0) throw std::invalid_argument("quantum agent: train_size 0");
  if (config_.votes < 1 || config_.votes % 2 == 0) {
    throw std::invalid_argument(
        fmt::format("quantum agent: votes {} must be odd and >= 1", config_.votes));
  }
}

void QuantumAgent::train(const std::vector<LabelledState>& examples, Rng& rng) {
  classifiers_.clear();
  losses_.clear();
  segment_sizes_.clear();
  if (examples.empty()) return;
  // Disjoint consecutive segments, one classifier each (as many as the data allow).
  const std::size_t votes =
      std::min<std::size_t>(static_cast<std::size_t>(config_.votes), examples.size());
  const std::size_t used_votes = votes % 2 == 0 ? votes - 1 : votes;
  const std::size_t size = examples.size() / used_votes;
  for (std::size_t v = 0; v < used_votes; ++v) {
    std::vector<svm::TrainingPoint> points;
    for (std::size_t j = v * size; j < (v + 1) * size; ++j)
      points.push_back({examples[j].x, examples[j].label});
    svm::ArgminConfig argmin;
    argmin.k = config_.k;
    argmin.noise = config_.noise;
    argmin.seed = rng();
    argmin.threads = config_.threads;
    const auto result = svm::train_argmin(*oracle_, points, argmin);
    classifiers_.emplace_back(*oracle_, config_.k, result.s_prime, config_.noise);
    losses_.push_back(result.loss);
    segment_sizes_.push_back(points.size());
  }
}

void QuantumAgent::learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) {
  const EnvKind kind = env.kind();
  deterministic_ = kind == EnvKind::deterministic;
  train_seed_ = rng();
  if (deterministic_) return;  // Lemma 6: the training states come with the episode
  CollectOptions options;
  options.max_examples = config_.train_size * static_cast<std::uint64_t>(config_.votes);
  if (kind == EnvKind::cliffwalk) {
    options.distinct = true;
    options.first_step_only = true;
  }
  const auto examples = collect_labelled_states(env, step_budget, rng, options);
  train(examples, rng);
}

void QuantumAgent::begin_episode() {
  if (!deterministic_) return;
  chain_.clear();
  classifiers_.clear();
}

int QuantumAgent::act(const envs::DlpObservation& observation, Rng& rng) {
  if (observation.label != 0) {
    chain_.push_back({observation.x, observation.label});
    return envs::action_of_label(observation.label);  // either action moves along the chain
  }
  if (observation.x == 0) return static_cast<int>(uniform_below(rng, 2));  // limbo
  if (deterministic_ && classifiers_.empty() && !chain_.empty()) {
    Rng train_rng(train_seed_);
    train(chain_, train_rng);
  }
  if (classifiers_.empty()) return static_cast<int>(uniform_below(rng, 2));
  int sum = 0;
  for (const auto& classifier : classifiers_) sum += classifier.predict(observation.x, rng);
  return sum > 0 ? envs::action_plus_one : envs::action_minus_one;
}

std::optional<double> QuantumAgent::probability_plus_one(const envs::DlpObservation& observation) {
  if (observation.label != 0) return observation.label > 0 ? 1.0 : 0.0;
  if (observation.x == 0) return 0.5;
  if (deterministic_ && classifiers_.empty() && !chain_.empty()) {
    Rng train_rng(train_seed_);
    train(chain_, train_rng);
  }
  if (classifiers_.empty()) return 0.5;
  const dlp::BigInt log_x = oracle_->log(observation.x);
  std::vector<double> plus;
  for (const auto& classifier : classifiers_) {
    const auto& decision = classifier.decision();
    const auto p = decision.probability_positive(
        decision.geometry().intersection(log_x, classifier.s_prime()));
    if (!p) return std::nullopt;
    plus.push_back(*p);
  }
  return majority_probability(plus);
}

nlohmann::json QuantumAgent::describe() const {
  nlohmann::json s_primes = nlohmann::json::array();
  for (const auto& c : classifiers_) s_primes.push_back(dlp::to_string(c.s_prime()));
  return {{"train_size", config_.train_size},
          {"votes", config_.votes},
          {"k", config_.k},
          {"noise", svm::to_string(config_.noise.kind)},
          {"shots", config_.noise.shots},
          {"classifiers", classifiers_.size()},
          {"segment_sizes", segment_sizes_},
          {"training_losses", losses_},
          {"s_prime", s_primes}};
}

}  // namespace pqrl::learners::agents
