#pragma once
/// \file
/// The real-vector instance of the environment contract (envs/basic_env.hpp):
/// envs::Env = BasicEnv<Eigen::VectorXd>, for classic control, the PQC-generated tasks
/// and CognitiveRadio. The DLP environments observe big integers and are the other
/// instance (envs/dlp/dlp_env.hpp). What a real-vector environment states beyond the
/// contract: its observation box and, where it has one, its internal state.
///
/// Time limits are the TimeLimit wrapper, which sets `truncated`; no environment folds
/// a time limit into `terminated`.

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

#include "pqrl/envs/basic_env.hpp"
#include "pqrl/envs/wrappers.hpp"

namespace pqrl::envs {

/// A box of real observations: componentwise bounds (±infinity where unbounded).
struct BoxSpace {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  /// Number of components.
  Eigen::Index dim() const { return low.size(); }
};

/// What real-vector environments state beyond the common contract.
template <>
class EnvProperties<Eigen::VectorXd> : public EnvBase {
 public:
  /// The environment type, so that a class deriving from envs::Env can keep naming
  /// it `Env` unqualified (as it could when Env was a class of its own).
  using Env = BasicEnv<Eigen::VectorXd>;

  /// Bounds of the observation.
  virtual BoxSpace observation_space() const = 0;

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

/// Abstract environment with real-vector observations and a discrete action space.
using Env = BasicEnv<Eigen::VectorXd>;

/// What one step of an Env returns. `observation` holds Gymnasium's float32
/// observation widened to double (so it compares equal to what Gymnasium prints).
using StepResult = Step<Eigen::VectorXd>;

/// Wrappers of real-vector environments forward the box and the state accessors;
/// set_state starts an episode (the wrapper's count restarts).
template <>
class ForwardingEnv<Eigen::VectorXd> : public WrapperBase<Eigen::VectorXd> {
 public:
  BoxSpace observation_space() const override { return inner().observation_space(); }
  /// The wrapped environment's state.
  Eigen::VectorXd state() const override { return inner().state(); }
  /// Sets the wrapped environment's state; the wrapper treats it as an episode start.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override {
    Eigen::VectorXd first = wrapped().set_state(state);
    on_start(first);
    return first;
  }

 protected:
  using WrapperBase<Eigen::VectorXd>::WrapperBase;
};

/// Gymnasium's TimeLimit for real-vector environments (envs/wrappers.hpp).
using TimeLimit = BasicTimeLimit<Eigen::VectorXd>;
/// A step budget for real-vector environments (envs/wrappers.hpp).
using StepBudget = BasicStepBudget<Eigen::VectorXd>;

}  // namespace pqrl::envs
