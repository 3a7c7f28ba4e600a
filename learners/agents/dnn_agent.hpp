#pragma once
/// \file
/// The DNN baseline: a dense softmax policy (learners::policies::DnnPolicy) on the
/// bit encoding of the observation, trained by the project's REINFORCE trainer
/// (learners::rl::ReinforceTrainer) within the agent's step budget. The encoding is
/// the n = bit_length(p) bits of x as ±1, then the shown label (0 where none): all a
/// classical agent sees, and nothing else.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pqrl/envs/env.hpp"
#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"

namespace pqrl::learners::agents {

/// The observation encoding: ±1 bits of x (num_bits entries), then the label.
Eigen::VectorXd encode_observation(const envs::DlpObservation& observation, long num_bits);

/// What the DNN agent trains on: a copy of `env` in a step budget of `budget` steps
/// (BudgetEnd::truncate: the step attempted once it is spent ends the episode,
/// `truncated`, reward 0, without stepping the DLP environment), seen through
/// encode_observation (an envs::ObservationTransform, id "<env id>/bits"). Every
/// clone is an independent copy: it copies the DLP environment and the count.
std::unique_ptr<envs::Env> dnn_training_env(const envs::DlpEnv& env, std::uint64_t budget);

/// Settings of DnnAgent.
struct DnnAgentConfig {
  std::vector<int> hidden = {16, 16};
  double learning_rate = 0.01;
  int batch_size = 10;
  /// Initialisation and training seed.
  std::uint64_t seed = 0;
};

/// REINFORCE-trained DNN policy on the bits of x.
class DnnAgent final : public Agent {
 public:
  explicit DnnAgent(DnnAgentConfig config) : config_(std::move(config)) {}
  std::string name() const override { return "dnn"; }
  /// Builds the network for bit_length(p) + 1 inputs and trains it on `env`
  /// (episodes until the budget is spent; none for a zero budget).
  void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) override;
  int act(const envs::DlpObservation& observation, Rng& rng) override;
  std::optional<double> probability_plus_one(const envs::DlpObservation& observation) override;
  nlohmann::json describe() const override;
  /// The steps the last learn() took on its training copy of the environment.
  std::uint64_t steps_on_copies() const override { return steps_used_; }

 private:
  DnnAgentConfig config_;
  std::unique_ptr<Policy> policy_;
  long num_bits_ = 1;
  long episodes_ = 0;
  std::uint64_t steps_used_ = 0;
  double last_mean_return_ = 0.0;
  Eigen::VectorXd probabilities_;
};

}  // namespace pqrl::learners::agents
