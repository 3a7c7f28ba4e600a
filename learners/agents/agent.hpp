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

/// The three DLP environments of Theorem 1, recognised from DlpEnv::id().
enum class EnvKind { sl, cliffwalk, deterministic };

/// Kind of `env` from its id ("SL-DLP", "Cliffwalk-DLP", "Deterministic-DLP");
/// throws std::invalid_argument naming an unknown id.
EnvKind env_kind(const envs::DlpEnv& env);
/// Short name of a kind: "sl", "cliffwalk", "deterministic".
std::string_view env_kind_name(EnvKind kind);
/// Kind from its short name; throws std::invalid_argument naming the text.
EnvKind parse_env_kind(std::string_view name);

/// The label of the state on which `action` was taken, as a classical agent infers
/// it from the reward alone (Lemma 4's argument): SL-DLP rewards +1/−1 for a
/// right/wrong label; Cliffwalk-DLP rewards 0/−1; Deterministic-DLP's test state
/// rewards +1/0 (its training states show the label and reward nothing: nullopt).
/// Throws std::out_of_range for a bad action, std::invalid_argument for a reward
/// the environment cannot give.
std::optional<int> label_from_reward(EnvKind kind, int action, double reward, bool labelled_state);

/// Interface of every agent of the experiment.
class Agent {
 public:
  virtual ~Agent() = default;

  /// Registry name, e.g. "quantum", "random", "tabular".
  virtual std::string name() const = 0;

  /// Interaction phase: the agent may reset and step `env` for at most
  /// `step_budget` steps in total (resets are free; BudgetedEnv enforces the cap),
  /// drawing its own randomness from `rng`.
  virtual void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) = 0;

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

/// A DlpEnv that forwards to another one and counts steps, throwing
/// std::logic_error on the step beyond its budget, so that an agent's learn() can
/// not exceed the interaction it was given. It does not forward the environment's
/// record of logs (its recorded_log answers nullopt): a quantum agent's simulation
/// oracle is attached to the real environment when the agent is made, so the
/// oracle stays the record's only reader.
class BudgetedEnv final : public envs::DlpEnv {
 public:
  /// Wraps `env` (not owned; must outlive this object) with a cap of `budget` steps.
  BudgetedEnv(envs::DlpEnv& env, std::uint64_t budget) : env_(env), budget_(budget) {}

  std::string id() const override { return env_.id(); }
  const dlp::BigInt& p() const override { return env_.p(); }
  const dlp::BigInt& g() const override { return env_.g(); }
  double gamma() const override { return env_.gamma(); }
  envs::DlpObservation reset(std::uint64_t seed) override { return env_.reset(seed); }
  envs::DlpObservation reset() override { return env_.reset(); }
  /// Forwards the step; throws std::logic_error once the budget is spent.
  envs::DlpStepResult step(int action) override;

  /// Steps taken so far.
  std::uint64_t steps() const { return steps_; }
  /// Steps still allowed.
  std::uint64_t remaining() const { return budget_ - steps_; }
  /// The wrapped environment.
  envs::DlpEnv& inner() const { return env_; }

 protected:
  std::optional<dlp::BigInt> recorded_log(const dlp::BigInt& x) const override;

 private:
  envs::DlpEnv& env_;
  std::uint64_t budget_;
  std::uint64_t steps_ = 0;
};

/// One labelled example, as an agent inferred it from the environment.
struct LabelledState {
  dlp::BigInt x;
  int label = 0;
};

}  // namespace pqrl::learners::agents
