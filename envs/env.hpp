#pragma once
/// \file
/// Gymnasium's environment contract in C++, for environments whose observations
/// are real vectors (classic control, the PQC-generated tasks, CognitiveRadio).
/// The DLP environments observe big integers and have their own interface
/// (envs/dlp_env.hpp).
///
/// Contract: reset(seed) returns the first observation; reset() continues the
/// environment's own seeded stream; step(action) returns {observation, reward,
/// terminated, truncated}; step before any reset, or after terminated/truncated,
/// throws std::logic_error; an action outside [0, num_actions()) throws
/// std::out_of_range naming it. Time limits are the TimeLimit wrapper, which sets
/// `truncated`; no environment folds a time limit into `terminated`.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

namespace pqrl::envs {

/// A box of real observations: componentwise bounds (±infinity where unbounded).
struct BoxSpace {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  /// Number of components.
  Eigen::Index dim() const { return low.size(); }
};

/// What one step returns. `observation` holds Gymnasium's float32 observation
/// widened to double (so it compares equal to what Gymnasium prints).
struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  bool done() const { return terminated || truncated; }
};

/// Abstract environment with a discrete action space {0, …, num_actions()-1}.
class Env {
 public:
  virtual ~Env() = default;

  /// Registry id, e.g. "CartPole-v1".
  virtual std::string id() const = 0;
  /// Reseeds the environment's generator with `seed` and starts an episode.
  virtual Eigen::VectorXd reset(std::uint64_t seed) = 0;
  /// Starts an episode, continuing the generator of the last reset(seed).
  virtual Eigen::VectorXd reset() = 0;
  /// Applies `action`; see the file comment for the errors it throws.
  virtual StepResult step(int action) = 0;
  /// Number of discrete actions.
  virtual int num_actions() const = 0;
  /// Bounds of the observation.
  virtual BoxSpace observation_space() const = 0;
  /// Independent copy with the same configuration and current state.
  virtual std::unique_ptr<Env> clone() const = 0;

  /// The environment's internal state (float64; e.g. CartPole's (x, ẋ, θ, θ̇)),
  /// from which the observation is computed. Environments that expose no state
  /// throw std::logic_error (the default).
  virtual Eigen::VectorXd state() const;
  /// Starts an episode in `state` (the layout of state()) instead of a drawn one and
  /// returns its observation; the generator is left as it is. Throws
  /// std::invalid_argument for a state of the wrong size or with bad components,
  /// std::logic_error for environments that do not support it (the default).
  virtual Eigen::VectorXd set_state(const Eigen::VectorXd& state);
};

/// Wrapper that ends episodes after `max_steps` steps by setting `truncated`
/// (on the step whose count reaches the limit; `terminated` may be true on the
/// same step), as Gymnasium's TimeLimit does.
class TimeLimit final : public Env {
 public:
  /// Throws std::invalid_argument when env is null or max_steps < 1.
  TimeLimit(std::unique_ptr<Env> env, int max_steps);

  std::string id() const override { return env_->id(); }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  StepResult step(int action) override;
  int num_actions() const override { return env_->num_actions(); }
  BoxSpace observation_space() const override { return env_->observation_space(); }
  std::unique_ptr<Env> clone() const override;
  /// The wrapped environment's state.
  Eigen::VectorXd state() const override { return env_->state(); }
  /// Sets the wrapped environment's state and starts counting steps from 0.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  /// The wrapped environment (for its state accessors).
  const Env& inner() const { return *env_; }
  int max_steps() const { return max_steps_; }
  int elapsed_steps() const { return elapsed_; }

 private:
  std::unique_ptr<Env> env_;
  int max_steps_;
  int elapsed_ = 0;
  bool done_ = true;
};

}  // namespace pqrl::envs
