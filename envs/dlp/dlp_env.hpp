#pragma once
/// \file
/// The interface of the DLP environments (SL-DLP, Cliffwalk-DLP, Deterministic-DLP),
/// whose states are elements x of Z_p^* of any size, and the one door through which
/// a *simulated* quantum agent may read the discrete logs an environment drew.
///
/// Where the simulation stands in for the quantum computer: the environments draw
/// their states as x = g^y from a known y (the labelled-point sampler of dlp/), so
/// they never solve a log. A real quantum agent would compute log_g(x) itself with
/// Shor's algorithm inside its feature map; our simulator instead reads y from the
/// environment's record through SimulationOracleAccess. Classical agents get a
/// DlpEnv& and DlpObservation values only: neither carries a log, and the record
/// is protected, so no classical code path reaches it without naming
/// SimulationOracleAccess explicitly.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::envs {

/// Action index for label +1 (the DLP environments' actions are the labels).
inline constexpr int action_plus_one = 0;
/// Action index for label −1.
inline constexpr int action_minus_one = 1;

/// Label (+1 or −1) of an action index; throws std::out_of_range for other indices.
int label_of_action(int action);
/// Action index of a label (+1 or −1); throws std::invalid_argument for other labels.
int action_of_label(int label);

/// What any agent, classical or quantum, sees of a DLP environment's state.
struct DlpObservation {
  /// The state: an element of Z_p^*, or 0 for a state outside the group
  /// (Deterministic-DLP's limbo).
  dlp::BigInt x;
  /// +1 or −1 where the environment shows the label (Deterministic-DLP's training
  /// states); 0 where it shows none.
  int label = 0;
  friend bool operator==(const DlpObservation&, const DlpObservation&) = default;
};

/// What one step returns.
struct DlpStepResult {
  DlpObservation observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  bool done() const { return terminated || truncated; }
};

class SimulationOracleAccess;

/// A DLP environment over the public group (p, g). Gymnasium's contract: reset(seed)
/// returns the first observation, reset() continues the environment's own stream,
/// step before reset or after the end throws std::logic_error, a bad action
/// std::out_of_range.
class DlpEnv {
 public:
  virtual ~DlpEnv() = default;

  /// Registry id, e.g. "SL-DLP".
  virtual std::string id() const = 0;
  /// The prime modulus (public).
  virtual const dlp::BigInt& p() const = 0;
  /// The generator of Z_p^* (public).
  virtual const dlp::BigInt& g() const = 0;
  /// Discount factor γ ∈ [0, 1].
  virtual double gamma() const = 0;

  virtual DlpObservation reset(std::uint64_t seed) = 0;
  virtual DlpObservation reset() = 0;
  virtual DlpStepResult step(int action) = 0;

 protected:
  /// log_g(x) for a state x this environment emitted and recorded, else nullopt.
  /// Reachable only through SimulationOracleAccess.
  virtual std::optional<dlp::BigInt> recorded_log(const dlp::BigInt& x) const = 0;

  friend class SimulationOracleAccess;
};

/// The single, explicitly named door to an environment's record of discrete logs.
/// Only the simulation oracle of the quantum agents (learners/svm/) calls it; it is
/// the simulator's stand-in for Shor's algorithm and never given to a classical agent.
class SimulationOracleAccess {
 public:
  /// log_g(x) if `env` emitted x and recorded its log, else nullopt.
  static std::optional<dlp::BigInt> recorded_log(const DlpEnv& env, const dlp::BigInt& x) {
    return env.recorded_log(x);
  }
};

}  // namespace pqrl::envs
