#pragma once
/// \file
/// The one agent interface of the separation experiment: an agent first interacts
/// with a DLP environment for a budget of steps (learn), then acts (act). Every
/// agent, quantum or classical, sees the environment only through envs::DlpEnv and
/// envs::DlpObservation {x, label}: neither carries a discrete log. The simulated
/// quantum agents additionally hold a learners::svm::SimulationOracle (the stand-in
/// for Shor's algorithm); no classical agent is ever given one.
///
/// Acting may depend on the current episode's history: in Deterministic-DLP the
/// labelled training states T of the chain arrive as observations with label ≠ 0,
/// and an agent labels the test state x_k from them (π(a | T, x_k), Lemma 6).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"

namespace pqrl::learners::agents {

/// The three DLP environments of Theorem 1: the environments' own typed kind.
using EnvKind = envs::DlpKind;

/// Kind of `env`: env.kind(), the environment's typed property.
inline EnvKind env_kind(const envs::DlpEnv& env) { return env.kind(); }
/// Short name of a kind: "sl", "cliffwalk", "deterministic".
inline std::string_view env_kind_name(EnvKind kind) { return envs::dlp_kind_name(kind); }
/// Kind from its registry id ("SL-DLP-v0", …) or short name ("sl", …); throws
/// std::invalid_argument naming anything else.
inline EnvKind parse_env_kind(std::string_view name) { return envs::parse_dlp_kind(name); }

/// The label a classical agent infers from the reward of `action` in an environment
/// of a kind: envs::label_from_reward, the environments' own reward meaning.
using envs::label_from_reward;

/// Interface of every agent of the experiment.
class Agent {
 public:
  virtual ~Agent() = default;

  /// Registry name, e.g. "quantum", "random", "tabular".
  virtual std::string name() const = 0;

  /// Interaction phase: the agent may reset and step `env`, or copies of it
  /// (env.clone()), for at most `step_budget` steps in total (resets are free;
  /// BudgetedEnv enforces the cap on `env`), drawing its own randomness from `rng`.
  virtual void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) = 0;

  /// Steps the last learn() took on copies of its environment, which a budget
  /// wrapper around the environment cannot see (the DNN agent trains on a copy); 0
  /// for agents that step the environment they are given.
  virtual std::uint64_t steps_on_copies() const { return 0; }

  /// Start of an evaluation episode: agents whose action depends on the episode's
  /// history (Deterministic-DLP) forget the previous episode's observations.
  virtual void begin_episode() {}

  /// The action (envs::action_plus_one / action_minus_one) for `observation`,
  /// possibly random (drawn from `rng`) and possibly depending on this episode's
  /// earlier observations.
  virtual int act(const envs::DlpObservation& observation, Rng& rng) = 0;

  /// π(+1 | x) of a memoryless agent, exactly, for the Eq. (11) value; nullopt when
  /// the agent cannot state it (its action depends on the history, or on noise it
  /// cannot integrate out).
  virtual std::optional<double> probability_plus_one(const envs::DlpObservation& observation) {
    return std::nullopt;
  }

  /// What the agent learned, for the results file (e.g. the quantum agent's s' and
  /// training-set sizes); an empty object by default. Never holds a log of a state
  /// the agent was not entitled to compute.
  virtual nlohmann::json describe() const { return nlohmann::json::object(); }
};

/// The step budget of an agent's learn(): an envs::DlpStepBudget that borrows the
/// environment and refuses (std::logic_error) the step beyond its budget, so that an
/// agent can not exceed the interaction it was given. Like every wrapper it does not
/// forward the environment's record of logs (an oracle attached to it finds nothing):
/// a quantum agent's simulation oracle is attached to the real environment when the
/// agent is made, so the oracle stays the record's only reader.
class BudgetedEnv final : public envs::DlpStepBudget {
 public:
  /// Wraps `env` (not owned; must outlive this object) with a cap of `budget` steps.
  BudgetedEnv(envs::DlpEnv& env, std::uint64_t budget)
      : envs::DlpStepBudget(env, budget, envs::BudgetEnd::refuse) {}
};

/// One labelled example, as an agent inferred it from the environment.
struct LabelledState {
  dlp::BigInt x;
  int label = 0;
};

}  // namespace pqrl::learners::agents
