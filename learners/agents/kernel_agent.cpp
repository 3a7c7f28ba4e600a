#include "pqrl/learners/agents/kernel_agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pqrl/learners/agents/collect.hpp"

namespace pqrl::learners::agents {

QuantumKernelAgent::QuantumKernelAgent(std::unique_ptr<svm::SimulationOracle> oracle,
                                       KernelAgentConfig config)
    : oracle_(std::move(oracle)), config_(config) {
  if (!oracle_) throw std::invalid_argument("quantum kernel agent: no simulation oracle");
  if (config_.train_size == 0) throw std::invalid_argument("quantum kernel agent: train_size 0");
  if (!(config_.c > 0.0))
    throw std::invalid_argument(fmt::format("quantum kernel agent: C {} <= 0", config_.c));
}

void QuantumKernelAgent::train(const std::vector<LabelledState>& examples) {
  svm_.reset();
  trained_on_ = 0;
  std::vector<svm::TrainingPoint> points;
  bool plus = false, minus = false;
  for (const auto& e : examples) {
    if (points.size() >= config_.train_size) break;
    points.push_back({e.x, e.label});
    (e.label > 0 ? plus : minus) = true;
  }
  if (!plus || !minus) return;  // one class seen: no SVM (act uniformly)
  svm::QuantumKernelConfig kc;
  kc.k = config_.k;
  kc.shots = config_.shots;
  kc.repair = config_.repair;
  kc.smo.c = config_.c;
  kc.seed = train_seed_;
  svm_.emplace(*oracle_, points, kc);
  trained_on_ = points.size();
}

void QuantumKernelAgent::learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) {
  const EnvKind kind = env.kind();
  deterministic_ = kind == EnvKind::deterministic;
  train_seed_ = rng();
  if (deterministic_) return;  // the training states come with the episode
  CollectOptions options;
  options.max_examples = config_.train_size;
  if (kind == EnvKind::cliffwalk) {
    options.distinct = true;
    options.first_step_only = true;
  }
  train(collect_labelled_states(env, step_budget, rng, options));
}

void QuantumKernelAgent::begin_episode() {
  if (!deterministic_) return;
  chain_.clear();
  svm_.reset();
}

int QuantumKernelAgent::act(const envs::DlpObservation& observation, Rng& rng) {
  if (observation.label != 0) {
    chain_.push_back({observation.x, observation.label});
    return envs::action_of_label(observation.label);
  }
  if (observation.x == 0) return static_cast<int>(uniform_below(rng, 2));  // limbo
  if (deterministic_ && !svm_ && !chain_.empty()) train(chain_);
  if (!svm_) return static_cast<int>(uniform_below(rng, 2));
  return envs::action_of_label(svm_->predict(observation.x, rng));
}

std::optional<double> QuantumKernelAgent::probability_plus_one(
    const envs::DlpObservation& observation) {
  if (observation.label != 0) return observation.label > 0 ? 1.0 : 0.0;
  if (observation.x == 0) return 0.5;
  if (deterministic_ && !svm_ && !chain_.empty()) train(chain_);
  if (!svm_) return 0.5;
  if (config_.shots != 0) return std::nullopt;
  return svm_->predict_noiseless(observation.x) > 0 ? 1.0 : 0.0;
}

nlohmann::json QuantumKernelAgent::describe() const {
  nlohmann::json j = {
      {"train_size", config_.train_size},         {"k", config_.k}, {"shots", config_.shots},
      {"repair", svm::to_string(config_.repair)}, {"C", config_.c}, {"trained_on", trained_on_}};
  if (svm_) {
    j["min_eigenvalue_before_repair"] = svm_->repair().min_eigenvalue_before;
    j["support_vectors"] = svm_->solution().support_vectors;
    j["smo_iterations"] = svm_->solution().iterations;
    j["training_cost"] = {{"state_evolutions", svm_->training_cost().state_evolutions},
                          {"kernel_entries", svm_->training_cost().kernel_entries},
                          {"shots", svm_->training_cost().shots}};
  }
  return j;
}

}  // namespace pqrl::learners::agents
