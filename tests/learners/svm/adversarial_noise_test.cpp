// The adversarial bounded-noise model of Appendix J.3: its three conditions, that it
// attains the Cantelli/Markov supremum, and that it dominates the mild uniform model.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pqrl/learners/svm/noise.hpp"
#include "pqrl/learners/svm/qsvm_run.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

TEST(AdversarialNoise, SamplesMeetTheThreeConditions) {
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  for (std::uint64_t R : {10ULL, 1000ULL, 100000ULL}) {
    const svm::NoisyDecision d(geo, {svm::NoiseKind::adversarial, R});
    for (long I : {0L, 30L, 45L, 46L, 55L, 64L}) {
      for (int label : {-1, +1}) {
        const double q = geo.overlap_of_intersection(BigInt(I));
        const auto law = d.adversarial_noise(BigInt(I), label);
        // Exact law: support within [−b, b], mean 0, variance ≤ 1/R.
        const double b = d.support_bound();
        ASSERT_LE(std::fabs(law.flip_point), b);
        ASSERT_LE(std::fabs(law.counter_point), b);
        const double pi = law.flip_probability;
        const double mean = pi * law.flip_point + (1 - pi) * law.counter_point;
        const double var =
            pi * law.flip_point * law.flip_point + (1 - pi) * law.counter_point * law.counter_point;
        EXPECT_NEAR(mean, 0.0, 1e-15 * b);
        EXPECT_LE(var, (1.0 / R) * (1 + 1e-12));
        // Samples.
        pqrl::Rng rng(R * 131 + static_cast<std::uint64_t>(I) * 2 + (label > 0));
        const int draws = 40000;
        double sum = 0.0, sum_sq = 0.0, max_abs = 0.0;
        for (int i = 0; i < draws; ++i) {
          const double e = d.estimate_overlap(BigInt(I), label, rng) - q;
          sum += e;
          sum_sq += e * e;
          max_abs = std::max(max_abs, std::fabs(e));
        }
        const double sample_var = sum_sq / draws;
        // e = (q + e) − q in doubles: the support bound is exact up to that rounding of q.
        EXPECT_LE(max_abs, b + 4 * std::numeric_limits<double>::epsilon() * geo.delta())
            << R << " " << I;
        EXPECT_NEAR(sum / draws, 0.0, 5 * std::sqrt(sample_var / draws) + 1e-15);
        // The sample mean of e² has standard deviation sqrt((E e⁴ − (E e²)²)/draws).
        const double f2 = law.flip_point * law.flip_point,
                     c2 = law.counter_point * law.counter_point;
        const double fourth = pi * f2 * f2 + (1 - pi) * c2 * c2;
        EXPECT_LE(sample_var,
                  1.0 / R + 5 * std::sqrt(std::max(fourth - var * var, 0.0) / draws) + 1e-30);
      }
    }
  }
}

TEST(AdversarialNoise, FlipProbabilityIsTheCantelliMarkovSupremum) {
  const svm::QsvmGeometry geo(BigInt(4094), 8);
  const double delta = geo.delta();
  for (std::uint64_t R : {3ULL, 300ULL, 30000ULL, 3000000ULL}) {
    const double v = 1.0 / static_cast<double>(R);
    const svm::NoisyDecision adversarial(geo, {svm::NoiseKind::adversarial, R});
    const svm::NoisyDecision uniform(geo, {svm::NoiseKind::bounded, R});
    for (long I = 0; I <= 256; ++I) {
      const BigInt big(I);
      const bool h = geo.positive(big);
      const double g = std::fabs(geo.overlap_of_intersection(big) - delta / 2);
      const double supremum = std::min(v / (v + g * g), delta / (delta + g));
      for (int label : {-1, +1}) {
        const double p_adv = *adversarial.probability_positive(big, label);
        const double wrong_adv = label > 0 ? 1 - p_adv : p_adv;
        const double p_uni = *uniform.probability_positive(big);
        const double wrong_uni = label > 0 ? 1 - p_uni : p_uni;
        if (h == (label > 0)) {
          EXPECT_NEAR(wrong_adv, supremum, 1e-9 * supremum) << R << " " << I;
        } else {
          EXPECT_EQ(wrong_adv, 1.0);  // already wrong: kept wrong
        }
        // The uniform law is one of the laws the adversary could pick.
        EXPECT_GE(wrong_adv, wrong_uni - 1e-12) << R << " " << I << " " << label;
      }
    }
    // The bulk (g = Δ/2): min(4/(4 + Δ²R), 2/3), Eq. (20) up to Δ²R/(Δ²R + 4).
    const double bulk = 1 - *adversarial.probability_positive(geo.feature_length(), +1);
    const double dr = delta * delta * static_cast<double>(R);
    EXPECT_NEAR(bulk, std::min(4 / (4 + dr), 2.0 / 3.0), 1e-12);
  }
}

TEST(AdversarialNoise, DecisionLawEqualsThresholdedEstimate) {
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  const svm::NoisyDecision d(geo, {svm::NoiseKind::adversarial, 400});
  for (long I : {0L, 40L, 46L, 52L, 64L}) {
    for (int label : {-1, +1}) {
      const double p = *d.probability_positive(BigInt(I), label);
      pqrl::Rng rng(static_cast<std::uint64_t>(I) * 2 + (label > 0));
      const int draws = 40000;
      int plus = 0;
      for (int i = 0; i < draws; ++i)
        plus += d.decide_from_estimate(d.estimate_overlap(BigInt(I), label, rng)) > 0;
      const double sigma = std::sqrt(std::max(p * (1 - p), 1e-4) / draws);
      EXPECT_NEAR(static_cast<double>(plus) / draws, p, 5 * sigma) << I << " " << label;
    }
  }
}

TEST(AdversarialNoise, ZeroBoundIsNoiseless) {
  const svm::QsvmGeometry geo(BigInt(4094), 7);
  const svm::NoisyDecision d(geo, {svm::NoiseKind::adversarial, 10, 0.0});
  pqrl::Rng rng(3);
  for (long I = 0; I <= 128; ++I) {
    const double truth = geo.positive(BigInt(I)) ? 1.0 : 0.0;
    for (int label : {-1, +1}) {
      ASSERT_EQ(*d.probability_positive(BigInt(I), label), truth);
      const double q = geo.overlap_of_intersection(BigInt(I));
      ASSERT_EQ(d.estimate_overlap(BigInt(I), label, rng), q);
    }
  }
}

TEST(AdversarialNoise, LabelFreeCallsAndBadValuesAreRefused) {
  const svm::QsvmGeometry geo(BigInt(22), 2);
  const svm::NoisyDecision d(geo, {svm::NoiseKind::adversarial, 10});
  pqrl::Rng rng(1);
  EXPECT_THROW(d.probability_positive(BigInt(1)), std::invalid_argument);
  try {
    d.estimate_overlap(0.1, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("needs the true label"));
  }
  try {
    d.probability_positive(BigInt(1), 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("label 0"));
  }
  try {
    svm::NoisyDecision(geo, {svm::NoiseKind::adversarial, 10, -0.5});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("-0.5"));
  }
  EXPECT_EQ(svm::parse_noise_kind("adversarial"), svm::NoiseKind::adversarial);
  EXPECT_EQ(svm::to_string(svm::NoiseKind::adversarial), "adversarial");
}

TEST(AdversarialNoise, ArgminAccuracyIsAtMostTheUniformModelsOnASeededFamily) {
  // 16-bit concepts, seeds 0..11, the proposed k and |X|; the same data for each model.
  svm::QsvmRunConfig base;
  base.bits = 16;
  base.test_size = 2000;
  const auto rows = svm::compare_noise_models(base, {300, 30000}, 12);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t r = 0; r < rows.size(); r += 3) {
    ASSERT_EQ(rows[r].noise, svm::NoiseKind::bounded);
    ASSERT_EQ(rows[r + 2].noise, svm::NoiseKind::adversarial);
    EXPECT_LE(rows[r + 2].test_accuracy, rows[r].test_accuracy) << rows[r].shots;
    EXPECT_GE(rows[r + 2].training_loss, rows[r].training_loss) << rows[r].shots;
  }
  // R = 300: Δ²R < 2 at k = 8, so the adversary errs on 2/3 of the bulk points.
  EXPECT_LT(rows[2].test_accuracy, 0.4);
  EXPECT_GT(rows[0].test_accuracy, 0.6);
}

}  // namespace
