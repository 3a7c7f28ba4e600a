#include "pqrl/learners/svm/noise.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pqrl/learners/svm/binomial.hpp"

namespace pqrl::learners::svm {

using dlp::BigInt;

std::string to_string(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::none:
      return "none";
    case NoiseKind::shots:
      return "shots";
    case NoiseKind::bounded:
      return "bounded";
    case NoiseKind::adversarial:
      return "adversarial";
  }
  return "none";
}

NoiseKind parse_noise_kind(const std::string& text) {
  if (text == "none") return NoiseKind::none;
  if (text == "shots") return NoiseKind::shots;
  if (text == "bounded") return NoiseKind::bounded;
  if (text == "adversarial") return NoiseKind::adversarial;
  throw std::invalid_argument(
      fmt::format("parse_noise_kind: noise '{}' is not none, shots, bounded or adversarial", text));
}

NoisyDecision::NoisyDecision(const QsvmGeometry& geometry, NoiseModel model)
    : geometry_(geometry), model_(model) {
  if (model_.kind != NoiseKind::none && model_.shots == 0) {
    throw std::invalid_argument(fmt::format(
        "noisy overlap: shots 0 for the {} noise model (need R >= 1)", to_string(model_.kind)));
  }
  if (model_.kind == NoiseKind::shots) {
    // m = ceil(R·2^k/N), exact.
    const BigInt num =
        dlp::from_u64(model_.shots) * geometry_.feature_length() + geometry_.order() - 1;
    threshold_ = dlp::to_u64(num / geometry_.order());
  }
  if (model_.kind == NoiseKind::bounded) {
    half_width_ = std::min(geometry_.delta(), std::sqrt(3.0 / static_cast<double>(model_.shots)));
  }
  if (model_.kind == NoiseKind::adversarial) {
    bound_ = model_.bound ? *model_.bound : geometry_.delta();
    if (!std::isfinite(bound_) || bound_ < 0.0) {
      throw std::invalid_argument(
          fmt::format("noisy overlap: adversarial bound {} is not a finite value >= 0", bound_));
    }
    // The law depends on the label: no label-free certain bands or bulk probabilities.
    negative_up_to_ = -1;
    positive_from_ = geometry_.feature_length() + 1;
    return;
  }
  // Bisection for the certain bands (the law is monotone in |I|; an unsummable tail
  // counts as uncertain, which it is: it only occurs near the threshold).
  const BigInt top = geometry_.feature_length();
  negative_up_to_ = -1;
  positive_from_ = top + 1;
  auto is_zero = [&](const BigInt& I) {
    const auto p = raw_probability_positive(I);
    return p && *p <= 0.0;
  };
  auto is_one = [&](const BigInt& I) {
    const auto p = raw_probability_positive(I);
    return p && *p >= 1.0;
  };
  if (!is_zero(BigInt(0))) {
    negative_up_to_ = -1;
  } else {
    BigInt lo(0), hi = top + 1;  // is_zero(lo), !is_zero(hi) (hi = 2^k + 1 is a sentinel)
    if (is_zero(top)) lo = top;
    while (hi - lo > 1) {
      const BigInt mid = (lo + hi) / 2;
      if (mid <= top && is_zero(mid))
        lo = mid;
      else
        hi = mid;
    }
    negative_up_to_ = lo;
  }
  if (!is_one(top)) {
    positive_from_ = top + 1;
  } else {
    BigInt lo(-1), hi = top;  // !is_one(lo) (sentinel), is_one(hi)
    while (hi - lo > 1) {
      const BigInt mid = (lo + hi) / 2;
      if (mid >= 0 && is_one(mid))
        hi = mid;
      else
        lo = mid;
    }
    positive_from_ = hi;
  }
  p_full_ = probability_positive(geometry_.feature_length());
  p_zero_ = probability_positive(BigInt(0));
}

std::optional<double> NoisyDecision::probability_positive(const BigInt& intersection) const {
  if (model_.kind == NoiseKind::adversarial) {
    throw std::invalid_argument(
        "noisy overlap: the adversarial noise model needs the true label of the point");
  }
  // The certain bands first, so that the law is monotone in |I| by construction
  // even where rounding of the tail sum would wobble at the 1e-16 level.
  if (intersection <= negative_up_to_) return 0.0;
  if (intersection >= positive_from_) return 1.0;
  return raw_probability_positive(intersection);
}

std::optional<double> NoisyDecision::raw_probability_positive(const BigInt& intersection) const {
  switch (model_.kind) {
    case NoiseKind::none:
      return geometry_.positive(intersection) ? 1.0 : 0.0;
    case NoiseKind::shots: {
      const double q = geometry_.overlap_of_intersection(intersection);
      return binomial_upper_tail(model_.shots, q, threshold_);
    }
    case NoiseKind::bounded: {
      const double q = geometry_.overlap_of_intersection(intersection);
      // Pr[q + e ≥ Δ/2] for e uniform on [-a, a].
      const double p = (q + half_width_ - geometry_.delta() / 2.0) / (2.0 * half_width_);
      return std::clamp(p, 0.0, 1.0);
    }
    case NoiseKind::adversarial:
      break;  // refused by the public callers
  }
  return 0.0;
}

namespace {

void check_label(int label) {
  if (label != 1 && label != -1) {
    throw std::invalid_argument(fmt::format("noisy overlap: label {} is neither +1 nor -1", label));
  }
}

}  // namespace

std::optional<double> NoisyDecision::probability_positive(const BigInt& intersection,
                                                          int label) const {
  check_label(label);
  if (model_.kind != NoiseKind::adversarial) return probability_positive(intersection);
  const bool h_positive = geometry_.positive(intersection);
  if (h_positive != (label > 0)) return h_positive ? 1.0 : 0.0;  // kept wrong: e ≡ 0
  const double flip = adversarial_noise(intersection, label).flip_probability;
  return h_positive ? 1.0 - flip : flip;
}

TwoPointNoise NoisyDecision::adversarial_noise(const BigInt& intersection, int label) const {
  check_label(label);
  if (model_.kind != NoiseKind::adversarial) {
    throw std::invalid_argument(fmt::format(
        "noisy overlap: the {} noise model has no adversarial law", to_string(model_.kind)));
  }
  const bool h_positive = geometry_.positive(intersection);
  if (h_positive != (label > 0)) return {};  // already misclassified: e ≡ 0 keeps it so
  const double q = geometry_.overlap_of_intersection(intersection);
  const double threshold = geometry_.delta() / 2.0;
  // The flip point: the nearest e beyond the threshold at which the decision J.3 writes
  // (q + e)/Δ ≥ 1/2 flips, found on the doubles: first the nearest flipped estimate t
  // next to Δ/2, then e = t − q, nudged while rounding of q + e undoes the flip.
  const double toward = h_positive ? -HUGE_VAL : HUGE_VAL;
  auto unflipped = [&](double estimate) {
    return (decide_from_estimate(estimate) > 0) == h_positive;
  };
  double t = threshold;
  for (int step = 0; step < 64 && unflipped(t); ++step) t = std::nextafter(t, toward);
  double e = t - q;
  for (int step = 0; step < 64 && unflipped(q + e); ++step) e = std::nextafter(e, toward);
  const double g = std::fabs(e);
  if (unflipped(q + e) || g > bound_) return {};
  if (g == 0.0) return {0.0, 0.0, 1.0};  // q sits on the threshold's wrong side already
  const double v = 1.0 / static_cast<double>(model_.shots);
  // Counter point c = min(v/g, b), rounded down until the variance g·c stays ≤ v.
  double c = std::min(v / g, bound_);
  while (c > 0.0 && g * c > v) c = std::nextafter(c, 0.0);
  if (c == 0.0) return {};
  TwoPointNoise law;
  law.flip_point = e;
  law.counter_point = h_positive ? c : -c;
  law.flip_probability = c / (g + c);
  return law;
}

int NoisyDecision::decide(const BigInt& intersection, const std::optional<double>& probability,
                          Rng& rng) const {
  if (!probability) {
    const double q = geometry_.overlap_of_intersection(intersection);
    return sample_binomial(rng, model_.shots, q) >= threshold_ ? +1 : -1;
  }
  return draw(*probability, rng);
}

double NoisyDecision::estimate_overlap(double q, Rng& rng) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(fmt::format("noisy overlap: overlap {} outside [0, 1]", q));
  }
  switch (model_.kind) {
    case NoiseKind::none:
      return q;
    case NoiseKind::shots:
      return static_cast<double>(sample_binomial(rng, model_.shots, q)) /
             static_cast<double>(model_.shots);
    case NoiseKind::bounded:
      return q + uniform(rng, -half_width_, half_width_);
    case NoiseKind::adversarial:
      throw std::invalid_argument(
          "noisy overlap: the adversarial noise model needs the true label of the point");
  }
  return q;
}

double NoisyDecision::estimate_overlap(const BigInt& intersection, int label, Rng& rng) const {
  check_label(label);
  const double q = geometry_.overlap_of_intersection(intersection);
  if (model_.kind != NoiseKind::adversarial) return estimate_overlap(q, rng);
  const TwoPointNoise law = adversarial_noise(intersection, label);
  if (law.flip_probability <= 0.0) return q;
  if (law.flip_probability >= 1.0) return q + law.flip_point;
  return q + (uniform01(rng) < law.flip_probability ? law.flip_point : law.counter_point);
}

int NoisyDecision::decide_from_estimate(double estimate) const {
  if (model_.kind == NoiseKind::shots) {
    // K = estimate·R is an integer up to rounding; recover it before the exact test.
    const double k = std::nearbyint(estimate * static_cast<double>(model_.shots));
    return k >= static_cast<double>(threshold_) ? +1 : -1;
  }
  return estimate / geometry_.delta() >= 0.5 ? +1 : -1;
}

}  // namespace pqrl::learners::svm
