#pragma once
/// \file
/// The noise models of Appendix J.3 and the noisy classifier h̃_{s'}:
///  - `none`: the exact overlap (the noiseless h_{s'} of Eq. 19);
///  - `shots`: the estimate K/R from R shots of the |0…0⟩⟨0…0| measurement,
///    K ~ Binomial(R, q) drawn exactly (q the true overlap). h̃ = +1 iff
///    K/R/Δ ≥ 1/2 ⇔ K ≥ m = ceil(R·2^k/(p-1)), an exact integer test;
///  - `bounded`: the paper's model q + e with e ∈ [-Δ, Δ], E e = 0, Var e ≤ 1/R.
///    We draw e uniform on [-a, a], a = min(Δ, sqrt(3/R)) (so Var e = min(a²/3, 1/R)).
///
/// The classifier only ever needs the decision, whose law depends on |I| alone:
/// probability_positive(|I|) gives Pr[h̃ = +1] exactly (shots: the binomial tail),
/// and decide() draws it with one uniform — the same law as estimating K/R and
/// thresholding, at O(1) cost. Where the tail cannot be summed cheaply (m within a
/// few standard deviations of a mean with a huge variance) decide() draws K itself.

#include <cstdint>
#include <optional>
#include <string>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/learners/svm/geometry.hpp"

namespace pqrl::learners::svm {

/// Which of the three models.
enum class NoiseKind { none, shots, bounded };

/// "none", "shots", "bounded".
std::string to_string(NoiseKind kind);
/// Inverse of to_string; throws std::invalid_argument naming the text.
NoiseKind parse_noise_kind(const std::string& text);

/// A noise model: its kind and R (ignored for `none`; ≥ 1 otherwise).
struct NoiseModel {
  NoiseKind kind = NoiseKind::none;
  std::uint64_t shots = 0;
};

/// The noisy classifier's decision law for one geometry and one noise model.
/// Immutable and thread-safe.
class NoisyDecision {
 public:
  /// Throws std::invalid_argument when shots == 0 for `shots` or `bounded`.
  NoisyDecision(const QsvmGeometry& geometry, NoiseModel model);

  const QsvmGeometry& geometry() const { return geometry_; }
  const NoiseModel& model() const { return model_; }

  /// Pr[h̃ = +1] for a pair with intersection |I|; nullopt only for `shots` where the
  /// tail would need too many terms (decide() then samples K). Exactly 0 or 1 in the
  /// certain bands below (where the tail is within rounding of 0 or 1).
  std::optional<double> probability_positive(const dlp::BigInt& intersection) const;
  /// Pr[h̃ = +1] for |I| = 2^k (the bulk of the +1 side), precomputed.
  const std::optional<double>& probability_full() const { return p_full_; }
  /// Pr[h̃ = +1] for |I| = 0 (the bulk of the -1 side), precomputed.
  const std::optional<double>& probability_zero() const { return p_zero_; }

  /// One draw of h̃ ∈ {+1, -1} given |I|; `probability` is the value of
  /// probability_positive(|I|) when the caller has it cached. Draws nothing when
  /// the probability is exactly 0 or 1 (so noiseless pairs cost no randomness).
  int decide(const dlp::BigInt& intersection, const std::optional<double>& probability,
             Rng& rng) const;
  int decide(const dlp::BigInt& intersection, Rng& rng) const {
    return decide(intersection, probability_positive(intersection), rng);
  }

  /// One draw of a decision with Pr[+1] = p: +1 when p ≥ 1, −1 when p ≤ 0 (no
  /// randomness consumed), else +1 iff uniform01(rng) < p.
  static int draw(double p, Rng& rng) {
    if (p >= 1.0) return +1;
    if (p <= 0.0) return -1;
    return uniform01(rng) < p ? +1 : -1;
  }

  /// One noisy estimate of the overlap q (shots: K/R with K ~ Binomial(R, q);
  /// bounded: q + e; none: q). Throws std::invalid_argument for q ∉ [0, 1].
  double estimate_overlap(double q, Rng& rng) const;

  /// The decision from an estimate, as J.3 writes it: +1 iff estimate/Δ ≥ 1/2
  /// (shots: the exact integer test on K = estimate·R).
  int decide_from_estimate(double estimate) const;

  /// Pr[h̃ = +1] is non-decreasing in |I|; it is exactly 0 for |I| ≤ certain_negative_up_to()
  /// and exactly 1 for |I| ≥ certain_positive_from() (found once by bisection), so
  /// pairs outside that band need neither a tail sum nor a draw.
  const dlp::BigInt& certain_negative_up_to() const { return negative_up_to_; }
  const dlp::BigInt& certain_positive_from() const { return positive_from_; }

  /// m = ceil(R·2^k/(p-1)), the least shot count K with h̃ = +1 (shots only).
  std::uint64_t shot_threshold() const { return threshold_; }
  /// a of the bounded model (bounded only).
  double bounded_half_width() const { return half_width_; }

 private:
  std::optional<double> raw_probability_positive(const dlp::BigInt& intersection) const;

  QsvmGeometry geometry_;
  NoiseModel model_;
  std::uint64_t threshold_ = 0;
  double half_width_ = 0.0;
  dlp::BigInt negative_up_to_;  // −1 when even |I| = 0 may give +1
  dlp::BigInt positive_from_;   // 2^k + 1 when even |I| = 2^k may give −1
  std::optional<double> p_full_;
  std::optional<double> p_zero_;
};

}  // namespace pqrl::learners::svm
