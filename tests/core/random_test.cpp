#include "pqrl/core/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

TEST(Splitmix64, MatchesReferenceSequenceFromZero) {
  // Reference values of Vigna's splitmix64.c for state 0.
  std::uint64_t state = 0;
  EXPECT_EQ(pqrl::splitmix64(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(pqrl::splitmix64(state), 0x6E789E6AA1B965F4ULL);
}

TEST(Rng, MatchesXoshiro256StarStarReference) {
  // Outputs of the reference xoshiro256starstar.c from state {1, 2, 3, 4}.
  auto rng = pqrl::Rng::from_state({1, 2, 3, 4});
  const std::array<std::uint64_t, 6> expected = {11520ULL,
                                                 0ULL,
                                                 1509978240ULL,
                                                 1215971899390074240ULL,
                                                 1216172134540287360ULL,
                                                 607988272756665600ULL};
  for (auto value : expected) EXPECT_EQ(rng(), value);
}

TEST(Rng, SameSeedSameStreamAndStateRoundTrips) {
  pqrl::Rng a(42), b(42), c(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a(), c());
  b();
  auto restored = pqrl::Rng::from_state(a.state());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(restored(), b());
}

TEST(Rng, AllZeroStateIsRejected) {
  EXPECT_THROW(pqrl::Rng::from_state({0, 0, 0, 0}), std::invalid_argument);
}

TEST(DeriveSeed, ChildrenDifferAcrossStreamsAndParents) {
  EXPECT_EQ(pqrl::derive_seed(1, 2), pqrl::derive_seed(1, 2));
  EXPECT_NE(pqrl::derive_seed(1, 2), pqrl::derive_seed(1, 3));
  EXPECT_NE(pqrl::derive_seed(1, 2), pqrl::derive_seed(2, 2));
}

TEST(UniformBelow, ChiSquareOnSixBinsIsPlausible) {
  pqrl::Rng rng(7);
  constexpr int bins = 6, draws = 60000;
  std::vector<int> counts(bins, 0);
  for (int i = 0; i < draws; ++i) ++counts[pqrl::uniform_below(rng, bins)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / bins) * (c - draws / bins) / double(draws / bins);
  // 5 degrees of freedom: P(chi2 > 20.5) ≈ 0.001.
  EXPECT_LT(chi2, 20.5);
  EXPECT_THROW(pqrl::uniform_below(rng, 0), std::invalid_argument);
}

TEST(UniformBelow, HandlesFullRangeBounds) {
  pqrl::Rng rng(9);
  const std::uint64_t n = (std::uint64_t{1} << 63) + 12345;
  for (int i = 0; i < 1000; ++i) EXPECT_LT(pqrl::uniform_below(rng, n), n);
}

TEST(StandardNormal, MomentsMatchWithinSamplingError) {
  pqrl::Rng rng(11);
  constexpr int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = pqrl::standard_normal(rng);
    sum += z;
    sum2 += z * z;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Standard errors: 1/sqrt(n) for the mean, sqrt(2/n) for the variance; 5 sigma.
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
}

TEST(SampleCategorical, FrequenciesMatchProbabilities) {
  pqrl::Rng rng(13);
  const std::vector<double> p = {0.1, 0.6, 0.3};
  constexpr int n = 100000;
  std::vector<int> counts(3, 0);
  for (int i = 0; i < n; ++i) ++counts[pqrl::sample_categorical(rng, p)];
  for (int k = 0; k < 3; ++k) {
    const double se = std::sqrt(p[k] * (1 - p[k]) / n);
    EXPECT_NEAR(counts[k] / double(n), p[k], 5 * se);
  }
  EXPECT_THROW(pqrl::sample_categorical(rng, std::vector<double>{}), std::invalid_argument);
}

}  // namespace
