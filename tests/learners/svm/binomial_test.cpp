#include "pqrl/learners/svm/binomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

namespace svm = pqrl::learners::svm;

// Exact pmf by direct products (small trials only).
std::vector<double> exact_pmf(int trials, double q) {
  std::vector<double> pmf(static_cast<std::size_t>(trials) + 1);
  for (int j = 0; j <= trials; ++j) {
    pmf[static_cast<std::size_t>(j)] =
        std::exp(std::lgamma(trials + 1.0) - std::lgamma(j + 1.0) - std::lgamma(trials - j + 1.0) +
                 j * std::log(q) + (trials - j) * std::log1p(-q));
  }
  return pmf;
}

// Upper 1e-6 quantile of χ² with `df` degrees of freedom (Wilson–Hilferty).
double chi2_critical(int df) {
  const double z = 4.753;  // one-sided 1e-6
  const double a = 2.0 / (9.0 * df);
  return df * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

void expect_distribution(std::uint64_t trials, double q, int draws, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  const auto pmf = exact_pmf(static_cast<int>(trials), q);
  std::vector<int> counts(pmf.size(), 0);
  for (int i = 0; i < draws; ++i) ++counts[svm::sample_binomial(rng, trials, q)];
  // Pool bins with expected count < 5 into their neighbours.
  double chi2 = 0.0, expected_pool = 0.0, observed_pool = 0.0;
  int df = -1;
  for (std::size_t j = 0; j < pmf.size(); ++j) {
    expected_pool += pmf[j] * draws;
    observed_pool += counts[j];
    if (expected_pool >= 5.0) {
      chi2 += (observed_pool - expected_pool) * (observed_pool - expected_pool) / expected_pool;
      expected_pool = observed_pool = 0.0;
      ++df;
    }
  }
  EXPECT_LT(chi2, chi2_critical(df)) << "trials " << trials << " q " << q << " df " << df;
}

TEST(Binomial, SmallTrialsMatchExactPmf) { expect_distribution(10, 0.3, 100000, 1); }

TEST(Binomial, SplittingPathMatchesExactPmf) {
  expect_distribution(1000, 0.02, 100000, 2);
  expect_distribution(700, 0.5, 100000, 3);
  expect_distribution(5000, 0.9, 50000, 4);
}

TEST(Binomial, HugeTrialsHaveBinomialMeanAndVariance) {
  for (double q : {0.3, 1e-6}) {
    const std::uint64_t trials = 1'000'000'000'000'000ULL;  // 1e15
    pqrl::Rng rng(5);
    const int draws = 20000;
    double sum = 0.0, sum_sq = 0.0;
    const double mean = trials * q, var = trials * q * (1 - q);
    for (int i = 0; i < draws; ++i) {
      const double z =
          (static_cast<double>(svm::sample_binomial(rng, trials, q)) - mean) / std::sqrt(var);
      sum += z;
      sum_sq += z * z;
    }
    // Standardised: mean 0 ± 5/√draws, variance 1 ± 5·√(2/draws).
    EXPECT_NEAR(sum / draws, 0.0, 5.0 / std::sqrt(draws)) << q;
    EXPECT_NEAR(sum_sq / draws, 1.0, 5.0 * std::sqrt(2.0 / draws)) << q;
  }
}

TEST(Binomial, EdgeProbabilitiesAndErrors) {
  pqrl::Rng rng(6);
  EXPECT_EQ(svm::sample_binomial(rng, 1000, 0.0), 0u);
  EXPECT_EQ(svm::sample_binomial(rng, 1000, 1.0), 1000u);
  EXPECT_EQ(svm::sample_binomial(rng, 0, 0.5), 0u);
  EXPECT_THROW(svm::sample_binomial(rng, 10, 1.5), std::invalid_argument);
}

TEST(Binomial, GammaHasMeanAndVarianceA) {
  for (double a : {1.0, 3.5, 1e6, 1e15}) {
    pqrl::Rng rng(7);
    const int draws = 20000;
    double sum = 0.0, sum_sq = 0.0;
    for (int i = 0; i < draws; ++i) {
      const double z = (svm::sample_gamma(rng, a) - a) / std::sqrt(a);
      sum += z;
      sum_sq += z * z;
    }
    EXPECT_NEAR(sum / draws, 0.0, 5.0 / std::sqrt(draws)) << a;
    EXPECT_NEAR(sum_sq / draws, 1.0, 6.0 * std::sqrt(2.0 / draws) * (a < 2 ? 2.0 : 1.0)) << a;
  }
}

TEST(Binomial, LogPmfMatchesLgammaAndSumsToOne) {
  const std::uint64_t trials = 2000;
  const double q = 0.37;
  long double total = 0.0L;
  for (std::uint64_t j = 0; j <= trials; ++j) {
    const long double lp = svm::binomial_log_pmf(j, trials, q);
    total += std::exp(lp);
    const double direct = std::lgamma(trials + 1.0) - std::lgamma(j + 1.0) -
                          std::lgamma(trials - j + 1.0) + j * std::log(q) +
                          (trials - j) * std::log1p(-q);
    if (direct > -700) {
      ASSERT_NEAR(static_cast<double>(lp), direct, 1e-9 * std::max(1.0, std::fabs(direct))) << j;
    }
  }
  EXPECT_NEAR(static_cast<double>(total), 1.0, 1e-12);
}

TEST(Binomial, UpperTailMatchesDirectSummation) {
  const int trials = 300;
  for (double q : {0.01, 0.2, 0.5, 0.93}) {
    const auto pmf = exact_pmf(trials, q);
    for (int m = 0; m <= trials; m += 3) {
      double direct = 0.0;
      for (int j = m; j <= trials; ++j) direct += pmf[static_cast<std::size_t>(j)];
      const auto tail = svm::binomial_upper_tail(trials, q, m);
      ASSERT_TRUE(tail.has_value());
      ASSERT_NEAR(*tail, direct, 1e-13 + 1e-11 * direct) << "q " << q << " m " << m;
    }
  }
  // Far tails are exactly 0 and 1; a near-mean tail of a huge variance is deferred.
  EXPECT_EQ(*svm::binomial_upper_tail(1'000'000'000'000ULL, 0.01, 5'000'000'000ULL), 1.0);
  EXPECT_EQ(*svm::binomial_upper_tail(1'000'000'000'000ULL, 0.01, 20'000'000'000ULL), 0.0);
  EXPECT_FALSE(svm::binomial_upper_tail(1'000'000'000'000'000ULL, 0.5, 500'000'000'000'000ULL, 1000)
                   .has_value());
}

TEST(Binomial, TailEqualsSampledFrequency) {
  const std::uint64_t trials = 100000;
  const double q = 0.01;
  const std::uint64_t m = 1010;  // about one standard deviation above the mean
  const double tail = *svm::binomial_upper_tail(trials, q, m);
  pqrl::Rng rng(8);
  const int draws = 40000;
  int hits = 0;
  for (int i = 0; i < draws; ++i) hits += svm::sample_binomial(rng, trials, q) >= m;
  EXPECT_NEAR(static_cast<double>(hits) / draws, tail, 5.0 * std::sqrt(tail * (1 - tail) / draws));
}

}  // namespace
