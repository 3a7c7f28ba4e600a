#pragma once
/// \file
/// Deterministic-DLP (Lemma 6, Appendix G): a POMDP chain of k training states
/// (x_j, f_s(x_j)), j < k, then a test state x_k shown without its label, then a
/// limbo state. Both actions move along the training chain with reward 0; at the
/// test state the correct action gives +1 and returns to x_0, a wrong one leads to
/// limbo, which loops forever with reward 0. Episodes have k+1 steps and the
/// environment keeps its position between episodes: after a failure every later
/// episode starts (and stays) in limbo.
///
/// Instances: one concept has exponentially many, (T, x_k) drawn through the
/// labelled-point sampler from an instance seed: reset(seed) draws the instance of
/// that seed and starts at x_0; reset() starts the next episode of the current
/// instance where the last one left off (x_0 or limbo). Episode ends set
/// `truncated` (the process itself never terminates).
/// Discount: γ = 1 by default, as in Lemma 6. Footnote 1 of the paper: the results hold
/// for any γ ∈ (0, 1] when the test state's reward is scaled to γ^(−k), so that its
/// discounted value, seen from x_0 k steps earlier, is γ^k · γ^(−k) = 1 as with γ = 1;
/// a policy answering correctly with probability q then has the per-episode discounted
/// value q for every γ (tests/envs/dlp/deterministic_dlp_test.cpp).
/// Observations: training states {x_j, f_s(x_j)}, the test state {x_k, 0}, limbo {0, 0}.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pqrl/envs/dlp/concept_env.hpp"

namespace pqrl::envs {

/// Configuration of Deterministic-DLP.
struct DeterministicDlpConfig {
  /// Number of training states k ≥ 1.
  int k = 64;
  /// Discount γ ∈ (0, 1]; the test state's reward is γ^(−k) (1 for γ = 1).
  double gamma = 1.0;
};

/// The Deterministic-DLP environment.
class DeterministicDlp final : public ConceptEnv {
 public:
  /// Throws std::domain_error for a non-generator g, std::invalid_argument for
  /// s ∉ [0, p−2], k < 1, γ ∉ (0, 1] or a test reward γ^(−k) too large for a double
  /// (naming the value).
  DeterministicDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s,
                   DeterministicDlpConfig config = {});

  /// "Deterministic-DLP-v0".
  std::string id() const override { return std::string(dlp_kind_id(kind())); }
  DlpKind kind() const override { return DlpKind::deterministic; }
  /// A copy with the same instance, state, generator and log record.
  std::unique_ptr<DlpEnv> clone() const override {
    return std::make_unique<DeterministicDlp>(*this);
  }
  double gamma() const override { return config_.gamma; }
  int k() const { return config_.k; }
  /// The reward of a correct answer at the test state, γ^(−k).
  double test_reward() const { return test_reward_; }

  DlpObservation reset(std::uint64_t seed) override;
  DlpObservation reset() override;
  /// Throws std::logic_error before the first reset or when the episode is over,
  /// std::out_of_range for a bad action.
  DlpStepResult step(int action) override;

  /// Position on the chain: 0…k−1 training, k test, k+1 limbo.
  int position() const { return position_; }
  bool in_limbo() const { return position_ == config_.k + 1; }
  /// The instance's test point x_k (public: it is shown at the test state anyway).
  const dlp::BigInt& test_point() const { return test_.x; }

 private:
  DlpObservation observe() const;

  DeterministicDlpConfig config_;
  double test_reward_ = 1.0;
  std::vector<dlp::LabelledPoint> training_;
  dlp::LabelledPoint test_;
  int position_ = 0;
  int elapsed_ = 0;
  bool has_instance_ = false;
  bool done_ = true;
};

}  // namespace pqrl::envs
