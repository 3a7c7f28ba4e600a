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

/// A DlpEnv seen as a real-vector envs::Env (observations encode_observation'd), with
/// a step budget shared by all its clones: once spent, episodes end (terminated,
/// reward 0) without stepping the DLP environment. Clones share the DLP environment,
/// so use one worker thread.
class DlpBitsEnv final : public envs::Env {
 public:
  /// Wraps `env` (not owned; must outlive every clone) with `budget` steps.
  DlpBitsEnv(envs::DlpEnv& env, std::uint64_t budget);
  std::string id() const override;
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  envs::StepResult step(int action) override;
  int num_actions() const override { return 2; }
  envs::BoxSpace observation_space() const override;
  std::unique_ptr<envs::Env> clone() const override;
  /// Steps taken on the DLP environment so far (by this object and its clones).
  std::uint64_t steps() const { return shared_->steps; }
  std::uint64_t budget() const { return shared_->budget; }

 private:
  struct Shared {
    envs::DlpEnv* env;
    std::uint64_t budget;
    std::uint64_t steps = 0;
  };
  explicit DlpBitsEnv(std::shared_ptr<Shared> shared) : shared_(std::move(shared)) {}
  std::shared_ptr<Shared> shared_;
  long num_bits_ = 1;
  envs::DlpObservation last_;
};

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

 private:
  DnnAgentConfig config_;
  std::unique_ptr<Policy> policy_;
  long num_bits_ = 1;
  long episodes_ = 0;
  double last_mean_return_ = 0.0;
  Eigen::VectorXd probabilities_;
};

}  // namespace pqrl::learners::agents
