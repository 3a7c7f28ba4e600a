#pragma once
/// \file
/// The DLP instance of the environment contract (envs/basic_env.hpp):
/// envs::DlpEnv = BasicEnv<DlpObservation>, for SL-DLP, Cliffwalk-DLP and
/// Deterministic-DLP, whose states are elements x of Z_p^* of any size; their typed
/// kind and its reward -> label meaning; and the one door through which a *simulated*
/// quantum agent may read the discrete logs an environment drew.
///
/// Where the simulation stands in for the quantum computer: the environments draw
/// their states as x = g^y from a known y (the labelled-point sampler of dlp/), so
/// they never solve a log. A real quantum agent would compute log_g(x) itself with
/// Shor's algorithm inside its feature map; our simulator instead reads y from the
/// environment's record through SimulationOracleAccess. Classical agents get a
/// DlpEnv& and DlpObservation values only: neither carries a log, and the record
/// is protected, so no classical code path reaches it without naming
/// SimulationOracleAccess explicitly. Wrappers (DlpTimeLimit, DlpStepBudget) do not
/// forward the record.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/envs/basic_env.hpp"
#include "pqrl/envs/wrappers.hpp"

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

/// The three DLP environments of Theorem 1.
enum class DlpKind { sl, cliffwalk, deterministic };

/// Short name of a kind: "sl", "cliffwalk", "deterministic".
std::string_view dlp_kind_name(DlpKind kind);
/// Registry id of a kind: "SL-DLP-v0", "Cliffwalk-DLP-v0", "Deterministic-DLP-v0".
std::string_view dlp_kind_id(DlpKind kind);
/// Kind from its registry id or its short name; throws std::invalid_argument naming
/// anything else.
DlpKind parse_dlp_kind(std::string_view name);

/// The label of the state on which `action` was taken, as a classical agent infers it
/// from the reward alone (Lemma 4's argument), in an environment of `kind`: SL-DLP
/// rewards +1/−1 for a right/wrong label; Cliffwalk-DLP 0/−1; Deterministic-DLP's test
/// state +1/0 (its training states show the label and reward nothing: nullopt for a
/// `labelled_state`). Throws std::out_of_range for a bad action, std::invalid_argument
/// for a reward the environment cannot give.
std::optional<int> label_from_reward(DlpKind kind, int action, double reward, bool labelled_state);

class SimulationOracleAccess;

/// What DLP environments state beyond the common contract: the public group (p, g),
/// γ, their kind (a typed property, never recovered from id()) and its reward meaning.
/// Their actions are the two labels (num_actions() = 2).
template <>
class EnvProperties<DlpObservation> : public EnvBase {
 public:
  /// The environment type, so that a class deriving from envs::DlpEnv can keep naming
  /// it `DlpEnv` unqualified.
  using DlpEnv = BasicEnv<DlpObservation>;

  /// The prime modulus (public).
  virtual const dlp::BigInt& p() const = 0;
  /// The generator of Z_p^* (public).
  virtual const dlp::BigInt& g() const = 0;
  /// Discount factor γ ∈ [0, 1].
  virtual double gamma() const = 0;
  /// Which of the three environments this is.
  virtual DlpKind kind() const = 0;
  /// Two actions: action_plus_one and action_minus_one.
  int num_actions() const override { return 2; }
  /// envs::label_from_reward for this environment's kind.
  std::optional<int> label_from_reward(int action, double reward, bool labelled_state) const {
    return envs::label_from_reward(kind(), action, reward, labelled_state);
  }

 protected:
  /// log_g(x) for a state x this environment emitted and recorded, else nullopt.
  /// Reachable only through SimulationOracleAccess.
  virtual std::optional<dlp::BigInt> recorded_log(const dlp::BigInt& x) const = 0;

  friend class SimulationOracleAccess;
};

/// A DLP environment over the public group (p, g) (the contract of envs/basic_env.hpp).
using DlpEnv = BasicEnv<DlpObservation>;

/// What one step of a DlpEnv returns.
using DlpStepResult = Step<DlpObservation>;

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

/// Wrappers of DLP environments forward the group, γ and the kind, but not the log
/// record: an oracle must be attached to the environment itself.
template <>
class ForwardingEnv<DlpObservation> : public WrapperBase<DlpObservation> {
 public:
  const dlp::BigInt& p() const override { return inner().p(); }
  const dlp::BigInt& g() const override { return inner().g(); }
  double gamma() const override { return inner().gamma(); }
  DlpKind kind() const override { return inner().kind(); }

 protected:
  using WrapperBase<DlpObservation>::WrapperBase;
  /// Always nullopt: wrappers never forward the record.
  std::optional<dlp::BigInt> recorded_log(const dlp::BigInt&) const override {
    return std::nullopt;
  }
};

/// Gymnasium's TimeLimit for DLP environments (envs/wrappers.hpp).
using DlpTimeLimit = BasicTimeLimit<DlpObservation>;
/// A step budget for DLP environments (envs/wrappers.hpp).
using DlpStepBudget = BasicStepBudget<DlpObservation>;

}  // namespace pqrl::envs
