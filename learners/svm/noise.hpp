#pragma once
/// \file
/// The noise models of Appendix J.3 and the noisy classifier h̃_{s'}:
///  - `none`: the exact overlap (the noiseless h_{s'} of Eq. 19);
///  - `shots`: the estimate K/R from R shots of the |0…0⟩⟨0…0| measurement,
///    K ~ Binomial(R, q) drawn exactly (q the true overlap). h̃ = +1 iff
///    K/R/Δ ≥ 1/2 ⇔ K ≥ m = ceil(R·2^k/(p-1)), an exact integer test;
///  - `bounded`: the paper's model q + e with e ∈ [-Δ, Δ], E e = 0, Var e ≤ 1/R.
///    We draw e uniform on [-a, a], a = min(Δ, sqrt(3/R)) (so Var e = min(a²/3, 1/R));
///  - `adversarial`: the same three conditions (with the support bound b, default Δ),
///    but at each estimate the adversary picks, among all laws of e meeting them, one
///    that maximises the probability of misclassifying the point (see below).
///
/// The adversary, derived. For one pair let y be the true label f_s(x), h the noiseless
/// decision and g the distance from q to the threshold Δ/2 (so h flips iff e crosses
/// −g when h = +1, or reaches +g when h = −1). "As far as the constraints allow" means
/// the largest Pr[h̃ ≠ y] any law of e with |e| ≤ b, E e = 0, Var e ≤ v = 1/R gives:
///  - h ≠ y (already wrong): e ≡ 0 keeps it wrong with probability 1;
///  - h = y: a flip needs e beyond g (one side). Two bounds hold for every such law:
///    Cantelli, Pr[e ≥ g] ≤ E(e+t)²/(g+t)² = (v+t²)/(g+t)², least at t = v/g: v/(v+g²);
///    and Markov on e + b ≥ 0 with E(e + b) = b: Pr[e ≥ g] ≤ b/(b+g). No flip is
///    possible when g > b. The two-point law e = ±g w.p. π, e = ∓c otherwise, with
///    c = min(v/g, b) and π = c/(g+c), has mean 0, variance g·c ≤ v and support within
///    [−b, b], and attains π = min(v/(v+g²), b/(b+g)), the smaller of the two bounds:
///    it is the supremum. (On the +1 side the flip needs e < −g strictly; we take the
///    nearest double beyond −g at which the threshold test flips.)
///  At the bulk points (q = Δ or 0, g = Δ/2, b = Δ) the flip probability is
///  min(4/(4 + Δ²R), 2/3): Eq. (20)'s Chebyshev bound 4/(Δ²R) is tight up to the factor
///  Δ²R/(Δ²R + 4), and for Δ²R < 2 the adversary errs on 2/3 of the points.
///  The adversarial law depends on |I| and the label; the label-free calls refuse it.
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
enum class NoiseKind { none, shots, bounded, adversarial };

/// "none", "shots", "bounded", "adversarial".
std::string to_string(NoiseKind kind);
/// Inverse of to_string; throws std::invalid_argument naming the text.
NoiseKind parse_noise_kind(const std::string& text);

/// A noise model: its kind and R (ignored for `none`; ≥ 1 otherwise).
struct NoiseModel {
  /// `none`.
  NoiseModel() = default;
  /// A kind, R and (adversarial only) the support bound; a constructor rather than an
  /// aggregate so that `{kind, shots}` stays complete.
  NoiseModel(NoiseKind kind_of, std::uint64_t shots_of,
             std::optional<double> bound_of = std::nullopt)
      : kind(kind_of), shots(shots_of), bound(bound_of) {}
  NoiseKind kind = NoiseKind::none;
  std::uint64_t shots = 0;
  /// `adversarial` only: the support bound b of |e| (finite, ≥ 0); unset: Δ, the paper's.
  std::optional<double> bound;
};

/// The adversary's law of e for one pair: e = flip_point with probability
/// flip_probability, else counter_point (both 0 and probability 0 when no flip helps).
struct TwoPointNoise {
  double flip_point = 0.0;
  double counter_point = 0.0;
  double flip_probability = 0.0;
};

/// The noisy classifier's decision law for one geometry and one noise model.
/// Immutable and thread-safe.
class NoisyDecision {
 public:
  /// Throws std::invalid_argument when shots == 0 for a noisy model, or an adversarial
  /// bound that is negative or not finite.
  NoisyDecision(const QsvmGeometry& geometry, NoiseModel model);

  const QsvmGeometry& geometry() const { return geometry_; }
  const NoiseModel& model() const { return model_; }

  /// Pr[h̃ = +1] for a pair with intersection |I|; nullopt only for `shots` where the
  /// tail would need too many terms (decide() then samples K). Exactly 0 or 1 in the
  /// certain bands below (where the tail is within rounding of 0 or 1). Throws
  /// std::invalid_argument for `adversarial`, whose law needs the label.
  std::optional<double> probability_positive(const dlp::BigInt& intersection) const;
  /// Pr[h̃ = +1] for a pair with intersection |I| whose true label is `label` (±1):
  /// the adversarial law, and the label-free one for the other models.
  std::optional<double> probability_positive(const dlp::BigInt& intersection, int label) const;
  /// The adversary's two-point law of e for a pair (|I|, true label) (adversarial only,
  /// else std::invalid_argument).
  TwoPointNoise adversarial_noise(const dlp::BigInt& intersection, int label) const;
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
  /// One draw of h̃ given |I| and the true label (what the adversary is told).
  int decide(const dlp::BigInt& intersection, int label, Rng& rng) const {
    return decide(intersection, probability_positive(intersection, label), rng);
  }

  /// One draw of a decision with Pr[+1] = p: +1 when p ≥ 1, −1 when p ≤ 0 (no
  /// randomness consumed), else +1 iff uniform01(rng) < p.
  static int draw(double p, Rng& rng) {
    if (p >= 1.0) return +1;
    if (p <= 0.0) return -1;
    return uniform01(rng) < p ? +1 : -1;
  }

  /// One noisy estimate of the overlap q (shots: K/R with K ~ Binomial(R, q);
  /// bounded: q + e; none: q). Throws std::invalid_argument for q ∉ [0, 1], and for
  /// `adversarial` (use the labelled overload).
  double estimate_overlap(double q, Rng& rng) const;
  /// One noisy estimate for a pair (|I|, true label): q + e with e drawn from the
  /// adversary's two-point law (adversarial), else as estimate_overlap(q, rng).
  double estimate_overlap(const dlp::BigInt& intersection, int label, Rng& rng) const;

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
  /// b, the adversary's support bound (adversarial only).
  double support_bound() const { return bound_; }

 private:
  std::optional<double> raw_probability_positive(const dlp::BigInt& intersection) const;

  QsvmGeometry geometry_;
  NoiseModel model_;
  std::uint64_t threshold_ = 0;
  double half_width_ = 0.0;
  double bound_ = 0.0;
  dlp::BigInt negative_up_to_;  // −1 when even |I| = 0 may give +1
  dlp::BigInt positive_from_;   // 2^k + 1 when even |I| = 2^k may give −1
  std::optional<double> p_full_;
  std::optional<double> p_zero_;
};

}  // namespace pqrl::learners::svm
