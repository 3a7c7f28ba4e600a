#pragma once
/// \file
/// SL-DLP (Lemma 4, Appendix G): the classification task of Liu et al. as a
/// degenerate MDP. States are i.i.d. uniform x ∈ Z_p^*, drawn as x = g^y with y
/// uniform (the log is known, never solved); the actions are the labels
/// (action_plus_one = 0 for +1, action_minus_one = 1 for −1); the reward is +1 for
/// the correct label f_s(x) and −1 otherwise; episodes have H steps (default 1),
/// discount γ. V_π(s0) = (1−γ^H)/(1−γ)·(2 Acc_π − 1) (H·(2 Acc − 1) for γ = 1).

#include <cstdint>
#include <memory>
#include <string>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/concept_env.hpp"

namespace pqrl::envs {

/// Configuration of SL-DLP.
struct SlDlpConfig {
  /// Episode length H ≥ 1.
  int horizon = 1;
  /// Discount γ ∈ [0, 1].
  double gamma = 1.0;
};

/// The SL-DLP environment. The final step of an episode sets `terminated` and
/// returns the state just labelled (no new draw); other steps return a fresh state.
class SlDlp final : public ConceptEnv {
 public:
  /// Throws std::domain_error for a non-generator g, std::invalid_argument for
  /// s ∉ [0, p−2], γ ∉ [0, 1] or horizon < 1 (naming the value).
  SlDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s, SlDlpConfig config = {});

  /// "SL-DLP-v0".
  std::string id() const override { return std::string(dlp_kind_id(kind())); }
  DlpKind kind() const override { return DlpKind::sl; }
  /// A copy with the same instance, state, generator and log record.
  std::unique_ptr<DlpEnv> clone() const override { return std::make_unique<SlDlp>(*this); }
  double gamma() const override { return config_.gamma; }
  int horizon() const { return config_.horizon; }

  DlpObservation reset(std::uint64_t seed) override;
  DlpObservation reset() override;
  DlpStepResult step(int action) override;

 private:
  SlDlpConfig config_;
  Rng rng_{0};  // reset() before any reset(seed) continues the stream of seed 0
  dlp::LabelledPoint current_;
  int elapsed_ = 0;
  bool done_ = true;
};

}  // namespace pqrl::envs
