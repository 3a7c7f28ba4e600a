#include "pqrl/learners/agents/dnn_agent.hpp"

#include <NTL/ZZ.h>

#include <algorithm>

#include "pqrl/envs/observation_transform.hpp"
#include "pqrl/learners/agents/classical_baselines.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::learners::agents {

Eigen::VectorXd encode_observation(const envs::DlpObservation& observation, long num_bits) {
  Eigen::VectorXd s(num_bits + 1);
  s.head(num_bits) = signed_bits(observation.x, num_bits);
  s[num_bits] = static_cast<double>(observation.label);
  return s;
}

std::unique_ptr<envs::Env> dnn_training_env(const envs::DlpEnv& env, std::uint64_t budget) {
  const long num_bits = NTL::NumBits(env.p());
  auto budgeted =
      std::make_unique<envs::DlpStepBudget>(env.clone(), budget, envs::BudgetEnd::truncate);
  return std::make_unique<envs::ObservationTransform<envs::DlpObservation>>(
      std::move(budgeted),
      [num_bits](const envs::DlpObservation& o) { return encode_observation(o, num_bits); },
      envs::BoxSpace{Eigen::VectorXd::Constant(num_bits + 1, -1.0),
                     Eigen::VectorXd::Constant(num_bits + 1, 1.0)},
      "bits");
}

void DnnAgent::learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) {
  num_bits_ = NTL::NumBits(env.p());
  policies::DnnConfig shape;
  shape.input_dim = num_bits_ + 1;
  shape.hidden = config_.hidden;
  Rng init(config_.seed);
  policies::DnnPolicy policy(shape, init);
  steps_used_ = 0;
  if (step_budget == 0) {
    policy_ = policy.clone();
    return;
  }
  const auto bits_env = dnn_training_env(env, step_budget);
  rl::TrainerConfig trainer_config;
  trainer_config.episodes = static_cast<long>(step_budget);  // each episode takes ≥ 1 step
  trainer_config.batch_size = config_.batch_size;
  trainer_config.gamma = env.gamma();
  trainer_config.default_learning_rate = config_.learning_rate;
  trainer_config.seed = rng();
  trainer_config.threads = 1;
  trainer_config.max_episode_steps = 1000;
  rl::ReinforceTrainer trainer(*bits_env, policy, trainer_config);
  // The trainer steps its own copy of bits_env. Every step it takes is one of the
  // curve's episode lengths, and it takes one beyond the budget (the truncating step)
  // only once the budget is spent; so the budget is spent exactly when the lengths
  // sum to at least step_budget, and the steps taken on the DLP environment are
  // min(step_budget, that sum). Stop at the first batch boundary after that.
  std::uint64_t lengths = 0;
  std::size_t counted = 0;
  while (!trainer.finished()) {
    trainer.train_batch();
    for (; counted < trainer.curve().size(); ++counted)
      lengths += static_cast<std::uint64_t>(trainer.curve()[counted].length);
    if (lengths >= step_budget) break;
  }
  steps_used_ = std::min(lengths, step_budget);
  episodes_ = trainer.episodes_done();
  last_mean_return_ = trainer.curve().empty() ? 0.0 : trainer.curve().back().mean_last_10;
  policy_ = trainer.policy().clone();
}

std::optional<double> DnnAgent::probability_plus_one(const envs::DlpObservation& observation) {
  if (!policy_) return 0.5;
  policy_->probabilities(encode_observation(observation, num_bits_), probabilities_);
  return probabilities_[envs::action_plus_one];
}

int DnnAgent::act(const envs::DlpObservation& observation, Rng& rng) {
  const double plus = *probability_plus_one(observation);
  return bernoulli(rng, plus) ? envs::action_plus_one : envs::action_minus_one;
}

nlohmann::json DnnAgent::describe() const {
  return {{"hidden", config_.hidden},
          {"learning_rate", config_.learning_rate},
          {"batch_size", config_.batch_size},
          {"episodes", episodes_},
          {"mean_last_10", last_mean_return_}};
}

}  // namespace pqrl::learners::agents
