#pragma once
/// \file
/// The one environment contract of pqrl, templated on the observation type, and the
/// base of the generic wrappers (envs/wrappers.hpp). Its two instances are
/// envs::Env = BasicEnv<Eigen::VectorXd> (classic control, the PQC tasks,
/// CognitiveRadio; envs/env.hpp) and envs::DlpEnv = BasicEnv<DlpObservation> (the DLP
/// environments; envs/dlp/dlp_env.hpp).
///
/// Contract (Gymnasium's): reset(seed) reseeds the environment's generator and returns
/// the first observation; reset() starts an episode continuing that generator;
/// step(action) returns {observation, reward, terminated, truncated}; step before any
/// reset, or after terminated/truncated, throws std::logic_error; an action outside
/// [0, num_actions()) throws std::out_of_range naming it. `terminated` means the
/// process reached a terminal state; `truncated` means the episode was cut from
/// outside (a time limit, a step budget) and is never folded into `terminated`.
/// clone() returns an independent copy: stepping the copy leaves the original as it was.
///
/// What an environment states beyond this contract depends on what it observes and
/// lives in EnvProperties<Obs>, specialised beside each observation type: real-vector
/// environments give their observation box and (optionally) their internal state;
/// DLP environments give their public group, γ, their kind and its reward meaning.

#include <cstdint>
#include <memory>
#include <string>

namespace pqrl::envs {

/// What one step returns.
template <class Obs>
struct Step {
  Obs observation{};
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  /// Whether the episode has ended (either way).
  bool done() const { return terminated || truncated; }
};

/// What every environment states, whatever it observes.
class EnvBase {
 public:
  virtual ~EnvBase() = default;
  /// Registry id, e.g. "CartPole-v1", "SL-DLP-v0".
  virtual std::string id() const = 0;
  /// Number of discrete actions {0, …, num_actions()−1}.
  virtual int num_actions() const = 0;
};

/// What environments observing `Obs` state beyond the common contract; specialised
/// for each observation type (the primary template is never defined).
template <class Obs>
class EnvProperties;

/// An environment observing `Obs` with a discrete action space (see the file comment
/// for the contract every implementation keeps).
template <class Obs>
class BasicEnv : public EnvProperties<Obs> {
 public:
  /// The observation type.
  using Observation = Obs;
  /// What step() returns.
  using StepType = Step<Obs>;

  /// Reseeds the environment's generator with `seed` and starts an episode.
  virtual Obs reset(std::uint64_t seed) = 0;
  /// Starts an episode, continuing the generator of the last reset(seed).
  virtual Obs reset() = 0;
  /// Applies `action`; see the file comment for the errors it throws.
  virtual Step<Obs> step(int action) = 0;
  /// Independent copy with the same configuration and current state.
  virtual std::unique_ptr<BasicEnv> clone() const = 0;
};

}  // namespace pqrl::envs
