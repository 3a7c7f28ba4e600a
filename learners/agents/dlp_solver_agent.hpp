#pragma once
/// \file
/// The DLP-solving classical agent: the quantum agents' learner with the quantum
/// computer replaced by the classical dlp solvers under a deterministic per-state
/// budget of group operations (dlp::dlog_with_budget). It sees only x and rewards,
/// like every classical agent, and computes log_g x itself:
///  - learn: gather `train_size` labelled states (as the quantum agent does), solve
///    their logs within the budget, place s' at the argmin of the training loss of
///    the noiseless log-space half-interval classifier over the solved logs;
///  - act: solve log_g x within the budget and answer h_{s'}(x); where the budget does
///    not suffice, act at random. If no training log could be solved, the agent knows
///    the DLP is beyond its budget and acts at random without trying again.
/// Where p − 1 is smooth (Pohlig–Hellman) or p is small it is near-optimal; on safe
/// primes beyond its budget it falls to chance. This row shows that the separation
/// rests on the hardness of discrete logs and nothing else.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pqrl/dlp/group.hpp"
#include "pqrl/learners/agents/agent.hpp"

namespace pqrl::learners::agents {

/// Settings of DlpSolverAgent.
struct DlpSolverConfig {
  /// Group operations allowed per discrete log (≥ 1).
  std::uint64_t max_group_operations = 1u << 18;
  /// Labelled states whose logs it tries to solve to locate s (≥ 1).
  std::uint64_t train_size = 512;
  /// Seed of the solvers' random walks (the answer never depends on it).
  std::uint64_t seed = 0;
};

/// s' minimising the training mistakes of h_{s'}(y) = +1 iff (y − s') mod N < N/2
/// over the candidates s' ∈ {y_j} (ties: the smallest j), for logs y_j ∈ [0, N)
/// with labels ±1; returns the index j. Throws std::invalid_argument when empty.
std::size_t fit_half_interval(const std::vector<dlp::BigInt>& logs, const std::vector<int>& labels,
                              const dlp::BigInt& order);

/// The classical agent that solves discrete logs within a budget.
class DlpSolverAgent final : public Agent {
 public:
  /// (group, g) is the public group of the environment (p − 1 factored, as any
  /// classical agent can do or be told). Throws std::invalid_argument for a zero
  /// budget or train_size, std::domain_error when g does not generate.
  DlpSolverAgent(dlp::Group group, dlp::BigInt g, DlpSolverConfig config);

  std::string name() const override { return "dlp-solver"; }
  void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) override;
  void begin_episode() override;
  int act(const envs::DlpObservation& observation, Rng& rng) override;
  std::optional<double> probability_plus_one(const envs::DlpObservation& observation) override;
  nlohmann::json describe() const override;

  /// log_g x if found within the budget (cached per state), else nullopt.
  std::optional<dlp::BigInt> solve(const dlp::BigInt& x);

 private:
  void fit(const std::vector<LabelledState>& examples);
  dlp::Group group_;
  dlp::BigInt g_;
  DlpSolverConfig config_;
  std::map<dlp::BigInt, std::optional<dlp::BigInt>> cache_;
  std::optional<dlp::BigInt> s_prime_;
  bool gave_up_ = false;
  bool deterministic_ = false;
  std::vector<LabelledState> chain_;
  std::uint64_t attempted_ = 0;
  std::uint64_t solved_ = 0;
};

}  // namespace pqrl::learners::agents
