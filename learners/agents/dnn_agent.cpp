#include "pqrl/learners/agents/dnn_agent.hpp"

#include <NTL/ZZ.h>

#include "pqrl/learners/agents/classical_baselines.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::learners::agents {

Eigen::VectorXd encode_observation(const envs::DlpObservation& observation, long num_bits) {
  Eigen::VectorXd s(num_bits + 1);
  s.head(num_bits) = signed_bits(observation.x, num_bits);
  s[num_bits] = static_cast<double>(observation.label);
  return s;
}

DlpBitsEnv::DlpBitsEnv(envs::DlpEnv& env, std::uint64_t budget)
    : shared_(std::make_shared<Shared>(Shared{&env, budget})), num_bits_(NTL::NumBits(env.p())) {}

std::string DlpBitsEnv::id() const { return shared_->env->id() + "/bits"; }

Eigen::VectorXd DlpBitsEnv::reset(std::uint64_t seed) {
  last_ = shared_->env->reset(seed);
  return encode_observation(last_, num_bits_);
}

Eigen::VectorXd DlpBitsEnv::reset() {
  last_ = shared_->env->reset();
  return encode_observation(last_, num_bits_);
}

envs::StepResult DlpBitsEnv::step(int action) {
  envs::StepResult result;
  if (shared_->steps >= shared_->budget) {
    // Budget spent: end the episode here without touching the DLP environment.
    result.observation = encode_observation(last_, num_bits_);
    result.terminated = true;
    return result;
  }
  ++shared_->steps;
  const envs::DlpStepResult r = shared_->env->step(action);
  last_ = r.observation;
  result.observation = encode_observation(last_, num_bits_);
  result.reward = r.reward;
  result.terminated = r.terminated;
  result.truncated = r.truncated;
  return result;
}

envs::BoxSpace DlpBitsEnv::observation_space() const {
  return {Eigen::VectorXd::Constant(num_bits_ + 1, -1.0),
          Eigen::VectorXd::Constant(num_bits_ + 1, 1.0)};
}

std::unique_ptr<envs::Env> DlpBitsEnv::clone() const {
  auto copy = std::unique_ptr<DlpBitsEnv>(new DlpBitsEnv(shared_));
  copy->num_bits_ = num_bits_;
  copy->last_ = last_;
  return copy;
}

void DnnAgent::learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) {
  num_bits_ = NTL::NumBits(env.p());
  policies::DnnConfig shape;
  shape.input_dim = num_bits_ + 1;
  shape.hidden = config_.hidden;
  Rng init(config_.seed);
  policies::DnnPolicy policy(shape, init);
  if (step_budget == 0) {
    policy_ = policy.clone();
    return;
  }
  DlpBitsEnv bits_env(env, step_budget);
  rl::TrainerConfig trainer_config;
  trainer_config.episodes = static_cast<long>(step_budget);  // each episode takes ≥ 1 step
  trainer_config.batch_size = config_.batch_size;
  trainer_config.gamma = env.gamma();
  trainer_config.default_learning_rate = config_.learning_rate;
  trainer_config.seed = rng();
  trainer_config.threads = 1;
  trainer_config.max_episode_steps = 1000;
  rl::ReinforceTrainer trainer(bits_env, policy, trainer_config);
  // The trainer's clone shares the step counter; stop at the first batch boundary
  // after the budget is spent.
  while (!trainer.finished()) {
    trainer.train_batch();
    if (bits_env.steps() >= step_budget) break;
  }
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
