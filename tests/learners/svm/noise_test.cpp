#include "pqrl/learners/svm/noise.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

TEST(NoisyDecision, ShotThresholdIsHandComputed) {
  const svm::QsvmGeometry geo(BigInt(22), 2);
  const svm::NoisyDecision d(geo, {svm::NoiseKind::shots, 100});
  EXPECT_EQ(d.shot_threshold(), 19u);  // ceil(100·4/22) = ceil(18.18)
  const svm::NoisyDecision exact(geo, {svm::NoiseKind::shots, 11});
  EXPECT_EQ(exact.shot_threshold(), 2u);  // 11·4/22 = 2 exactly
}

TEST(NoisyDecision, InfiniteShotsEqualNoiselessForEveryIntersection) {
  for (long k : {3L, 6L, 9L}) {
    const svm::QsvmGeometry geo(BigInt(4094), k);
    const svm::NoisyDecision shots(geo, {svm::NoiseKind::shots, std::uint64_t{1} << 62});
    const svm::NoisyDecision bounded(geo, {svm::NoiseKind::bounded, std::uint64_t{1} << 62});
    const svm::NoisyDecision none(geo, {svm::NoiseKind::none, 0});
    pqrl::Rng rng(1);
    for (long I = 0; I <= (1L << k); ++I) {
      const double truth = geo.positive(BigInt(I)) ? 1.0 : 0.0;
      ASSERT_EQ(*shots.probability_positive(BigInt(I)), truth) << k << " " << I;
      ASSERT_EQ(*bounded.probability_positive(BigInt(I)), truth) << k << " " << I;
      ASSERT_EQ(*none.probability_positive(BigInt(I)), truth);
      ASSERT_EQ(shots.decide(BigInt(I), rng), truth > 0 ? 1 : -1);
    }
  }
}

TEST(NoisyDecision, DecisionLawEqualsThresholdedEstimate) {
  // For a partial overlap near the threshold, Pr[h̃ = +1] from the tail equals the
  // frequency of thresholding K/R with K drawn shot by shot.
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  for (auto kind : {svm::NoiseKind::shots, svm::NoiseKind::bounded}) {
    const svm::NoisyDecision d(geo, {kind, 400});
    for (long I : {40L, 46L, 52L, 64L}) {
      const double p = *d.probability_positive(BigInt(I));
      const double q = geo.overlap_of_intersection(BigInt(I));
      pqrl::Rng rng(static_cast<std::uint64_t>(I));
      const int draws = 40000;
      int plus = 0;
      for (int i = 0; i < draws; ++i)
        plus += d.decide_from_estimate(d.estimate_overlap(q, rng)) > 0;
      const double sigma = std::sqrt(std::max(p * (1 - p), 1e-4) / draws);
      EXPECT_NEAR(static_cast<double>(plus) / draws, p, 5 * sigma)
          << svm::to_string(kind) << " I " << I;
    }
  }
}

TEST(NoisyDecision, BoundedModelMeetsItsThreeConditions) {
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  for (std::uint64_t R : {10ULL, 1000ULL, 100000ULL}) {
    const svm::NoisyDecision d(geo, {svm::NoiseKind::bounded, R});
    pqrl::Rng rng(R);
    const int draws = 50000;
    const double q = 0.05;
    double sum = 0.0, sum_sq = 0.0, max_abs = 0.0;
    for (int i = 0; i < draws; ++i) {
      const double e = d.estimate_overlap(q, rng) - q;
      sum += e;
      sum_sq += e * e;
      max_abs = std::max(max_abs, std::fabs(e));
    }
    const double var = sum_sq / draws;
    EXPECT_LE(max_abs, geo.delta());                                     // e ∈ [−Δ, Δ]
    EXPECT_NEAR(sum / draws, 0.0, 5 * std::sqrt(var / draws) + 1e-300);  // E e = 0
    EXPECT_LE(var, (1.0 / R) * (1 + 5 * std::sqrt(2.0 / draws)));        // Var e ≤ 1/R
  }
}

TEST(NoisyDecision, ShotNoiseObeysChebyshevBoundOfEq20) {
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  const double delta = geo.delta();
  for (std::uint64_t R : {200ULL, 2000ULL}) {
    const svm::NoisyDecision d(geo, {svm::NoiseKind::shots, R});
    pqrl::Rng rng(R + 1);
    const int draws = 40000;
    int large = 0;
    for (int i = 0; i < draws; ++i)
      large += std::fabs(d.estimate_overlap(delta, rng) - delta) >= delta / 2;
    const double bound = 4.0 / (delta * delta * static_cast<double>(R));
    EXPECT_LE(static_cast<double>(large) / draws, bound + 5 * std::sqrt(bound / draws));
  }
}

TEST(NoisyDecision, BadInputsNameTheValue) {
  const svm::QsvmGeometry geo(BigInt(22), 2);
  EXPECT_THROW(svm::NoisyDecision(geo, {svm::NoiseKind::shots, 0}), std::invalid_argument);
  EXPECT_THROW(svm::parse_noise_kind("loud"), std::invalid_argument);
  EXPECT_EQ(svm::parse_noise_kind("bounded"), svm::NoiseKind::bounded);
  const svm::NoisyDecision d(geo, {svm::NoiseKind::shots, 10});
  pqrl::Rng rng(1);
  try {
    d.estimate_overlap(1.5, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("1.5"));
  }
}

}  // namespace
