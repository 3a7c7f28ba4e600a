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
  }
  return "none";
}

NoiseKind parse_noise_kind(const std::string& text) {
  if (text == "none") return NoiseKind::none;
  if (text == "shots") return NoiseKind::shots;
  if (text == "bounded") return NoiseKind::bounded;
  throw std::invalid_argument(
      fmt::format("parse_noise_kind: noise '{}' is not none, shots or bounded", text));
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
  }
  return 0.0;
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
  }
  return q;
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
