#pragma once
/// \file
/// Cliffwalk-DLP (Lemma 5, Appendix H): the p−1 states of Z_p^* in their natural
/// order 1, 2, …, p−1 with a circular boundary (the correct action on p−1 leads to
/// 1). In state i the correct action f_s(i) gives reward 0 and leads to i+1 with
/// probability 1−δ, or slips to a uniformly random state with probability δ; a
/// wrong action gives −1 and ends the episode (Eq. 11). Each episode starts in a
/// uniformly random state; discount γ; `horizon` truncates episodes for simulation.
///
/// Labels. Resets and slips draw states through the labelled-point sampler (log
/// known, nothing solved). A deterministic move to i+1 needs f_s(i+1), hence
/// log_g(i+1): the environment solves it itself and caches every log it learns (the
/// same record the simulation oracle reads). Where p − 1 has a large prime part (a
/// safe prime), it solves through an index-calculus table for (p, g)
/// (dlog_precomputation.hpp): given in the config (the experiment loads it from its
/// on-disk cache), or built in memory at the first deterministic move; each further
/// log is one descent. That cost is the environment's (precomputation_cost(),
/// labelling_work()), never an agent's. So:
///  - δ = 1: exact and fast for p of any size (no move is deterministic);
///  - p−1 smooth (dlp::random_smooth_prime): exact at any size (Pohlig–Hellman);
///  - safe primes up to 200 bits: exact (a 128-bit table takes ~30 s of CPU once,
///    each further log ~10 ms); beyond, only while the per-log budget covers rho,
///    else step() throws std::runtime_error naming the state.
/// The cliff is deliberately not reordered in log space (x → x·g): consecutive
/// labels would then be constant along the path and hand memory-based classical
/// agents the answer.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/concept_env.hpp"
#include "pqrl/envs/dlp/dlog_precomputation.hpp"

namespace pqrl::envs {

/// Configuration of Cliffwalk-DLP.
struct CliffwalkDlpConfig {
  /// Slip probability δ ∈ [0, 1].
  double delta = 0.86;
  /// Discount γ ∈ [0, 1].
  double gamma = 0.9;
  /// Truncate episodes after this many steps (≥ 1), or never.
  std::optional<int> horizon;
  /// Group operations allowed for one log_g(i+1) beyond the precomputation (a descent
  /// with a table; rho or Pohlig–Hellman without).
  std::uint64_t max_group_operations_per_log = std::uint64_t{1} << 26;
  /// The index-calculus precomputation for (p, g) (dlog_precomputation.hpp), or null:
  /// then built in memory at the first deterministic move where
  /// needs_dlog_precomputation holds.
  std::shared_ptr<const DlogPrecomputation> precomputation;
};

/// The Cliffwalk-DLP environment.
class CliffwalkDlp final : public ConceptEnv {
 public:
  /// Throws std::domain_error for a non-generator g, std::invalid_argument for
  /// s ∉ [0, p−2], δ or γ ∉ [0, 1], or horizon < 1 (naming the value).
  CliffwalkDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s, CliffwalkDlpConfig config = {});

  /// "Cliffwalk-DLP-v0".
  std::string id() const override { return std::string(dlp_kind_id(kind())); }
  DlpKind kind() const override { return DlpKind::cliffwalk; }
  /// A copy with the same instance, state, generator and log record.
  std::unique_ptr<DlpEnv> clone() const override { return std::make_unique<CliffwalkDlp>(*this); }
  double gamma() const override { return config_.gamma; }
  double slip_probability() const { return config_.delta; }
  const CliffwalkDlpConfig& config() const { return config_; }

  DlpObservation reset(std::uint64_t seed) override;
  DlpObservation reset() override;
  /// Throws std::logic_error when the episode is over, std::out_of_range for a bad
  /// action, std::runtime_error when log_g(i+1) is beyond the solver budget.
  DlpStepResult step(int action) override;

  /// Number of slips so far (over all episodes since construction), for tests.
  std::uint64_t slips() const { return slips_; }
  /// Number of logs solved for deterministic moves (cache misses).
  std::uint64_t solved_logs() const { return solved_; }
  /// The environment's precomputation and its cost (nullopt while it has none).
  std::optional<DlogPrecomputationCost> precomputation_cost() const;
  /// Group operations the environment spent on the logs of its deterministic moves
  /// (descents, or whole logs without a table), the precomputation not included.
  std::uint64_t labelling_work() const { return labelling_work_; }

 private:
  int label_of_state(const dlp::BigInt& x);

  CliffwalkDlpConfig config_;
  Rng rng_{0};  // reset() before any reset(seed) continues the stream of seed 0
  dlp::LabelledPoint current_;
  int elapsed_ = 0;
  bool done_ = true;
  std::uint64_t slips_ = 0;
  std::uint64_t solved_ = 0;
  std::uint64_t labelling_work_ = 0;
};

}  // namespace pqrl::envs
