#include "pqrl/envs/dlp/cliffwalk_value.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "tests/envs/dlp/dlp_test_groups.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace envs = pqrl::envs;

// A fixed stochastic policy: Pr[action +1 | x], a function of x only.
double prob_plus(long x) { return 0.5 + 0.45 * std::sin(0.7 * static_cast<double>(x)); }

std::vector<double> correct_probabilities(const std::vector<int>& labels) {
  std::vector<double> pi(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double q = prob_plus(static_cast<long>(i) + 1);
    pi[i] = labels[i] > 0 ? q : 1.0 - q;
  }
  return pi;
}

TEST(CliffwalkBounds, PublishedConstants) {
  EXPECT_DOUBLE_EQ(envs::cliffwalk_random_value(0.9), -1.0 / 1.1);
  EXPECT_DOUBLE_EQ(envs::cliffwalk_random_value(0.0), -0.5);
  // Appendix H.3.1: g(0.51, 0.86, 0.9) ≈ 0.0995 < 0.1 (hand: −0.49/0.605260 + 1/1.1).
  EXPECT_NEAR(envs::cliffwalk_hardness_gap(0.51, 0.86, 0.9), 0.0995215, 5e-8);
  // H.3.2: Acc ≥ 0.99 and γ ≤ 0.9 give V ≥ −0.1.
  EXPECT_NEAR(envs::cliffwalk_lower_bound(0.99, 0.9), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(envs::cliffwalk_upper_bound(1.0, 0.9, 0.86), 0.0);
  // g is increasing in x and decreasing in δ (the proof's (i) and (ii)).
  EXPECT_LT(envs::cliffwalk_hardness_gap(0.4, 0.86, 0.9),
            envs::cliffwalk_hardness_gap(0.51, 0.86, 0.9));
  EXPECT_LT(envs::cliffwalk_hardness_gap(0.51, 0.95, 0.9),
            envs::cliffwalk_hardness_gap(0.51, 0.86, 0.9));
  // (iii) g(0.51, 0.86, γ) increases in γ on [0, 1).
  for (double gamma = 0.0; gamma < 0.99; gamma += 0.01) {
    EXPECT_LT(envs::cliffwalk_hardness_gap(0.51, 0.86, gamma),
              envs::cliffwalk_hardness_gap(0.51, 0.86, gamma + 0.01));
  }
}

TEST(CliffwalkBounds, BadArgumentsNameTheValue) {
  EXPECT_THROW(envs::cliffwalk_random_value(1.5), std::invalid_argument);
  EXPECT_THROW(envs::cliffwalk_lower_bound(0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(envs::cliffwalk_upper_bound(1.0, 1.0, 1.0), std::domain_error);
  EXPECT_THROW(envs::cliffwalk_hardness_gap(1.0, 1.0, 1.0), std::domain_error);
  try {
    envs::cliffwalk_upper_bound(-0.2, 0.5, 0.5);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("accuracy -0.2"));
  }
}

TEST(CliffwalkExactValue, RandomAndOptimalPoliciesMatchClosedForms) {
  for (double gamma : {0.0, 0.5, 0.9}) {
    for (double delta : {0.0, 0.3, 0.86, 1.0}) {
      const std::vector<double> random(100, 0.5), optimal(100, 1.0);
      EXPECT_NEAR(envs::cliffwalk_exact_values(random, gamma, delta).initial_value,
                  -1.0 / (2.0 - gamma), 1e-12);
      EXPECT_NEAR(envs::cliffwalk_exact_values(optimal, gamma, delta).initial_value, 0.0, 1e-12);
    }
  }
}

TEST(CliffwalkExactValue, CycleSolveEqualsDenseLuSolve) {
  const pqrl::testing::SmallGroup G(263);
  const auto labels = envs::all_labels(pqrl::dlp::Concept(G.group, G.g, BigInt(50)));
  const auto pi = correct_probabilities(labels);
  for (double delta : {0.0, 0.4, 0.86, 1.0}) {
    const auto fast = envs::cliffwalk_exact_values(pi, 0.9, delta);
    const auto dense = envs::cliffwalk_exact_values_dense(pi, 0.9, delta);
    ASSERT_EQ(fast.values.size(), dense.values.size());
    for (std::size_t i = 0; i < fast.values.size(); ++i)
      EXPECT_NEAR(fast.values[i], dense.values[i], 1e-11);
    // Eq. (11) itself, state by state.
    for (std::size_t i = 0; i < pi.size(); ++i) {
      const double next = fast.values[(i + 1) % pi.size()];
      const double rhs =
          pi[i] * 0.9 * ((1 - delta) * next + delta * fast.initial_value) - (1 - pi[i]);
      EXPECT_NEAR(fast.values[i], rhs, 1e-12);
    }
  }
}

TEST(CliffwalkExactValue, AllLabelsAgreeWithTheBruteForceConcept) {
  const pqrl::testing::SmallGroup G(83);
  const pqrl::dlp::Concept truth(G.group, G.g, BigInt(30));
  const auto labels = envs::all_labels(truth);
  int plus = 0;
  for (long x = 1; x < 83; ++x) {
    EXPECT_EQ(labels[static_cast<std::size_t>(x - 1)], truth.label(BigInt(x)));
    plus += labels[static_cast<std::size_t>(x - 1)] > 0;
  }
  EXPECT_EQ(plus, 41);
}

// Eqs. (12)–(13) bracket the exact value, which matches a Monte-Carlo estimate from
// the environment (tolerance: 5 standard errors of the sample mean).
TEST(CliffwalkExactValue, BoundsBracketExactValueWhichMatchesMonteCarlo) {
  const pqrl::testing::SmallGroup G(263);
  const BigInt s(200);
  const auto labels = envs::all_labels(pqrl::dlp::Concept(G.group, G.g, s));
  const auto pi = correct_probabilities(labels);
  const double gamma = 0.9;
  for (double delta : {0.3, 0.86}) {
    const auto exact = envs::cliffwalk_exact_values(pi, gamma, delta);
    EXPECT_LE(exact.initial_value,
              envs::cliffwalk_upper_bound(exact.accuracy, gamma, delta) + 1e-12);
    EXPECT_GE(exact.initial_value, envs::cliffwalk_lower_bound(exact.accuracy, gamma) - 1e-12);

    envs::CliffwalkDlpConfig config;
    config.delta = delta;
    config.gamma = gamma;
    envs::CliffwalkDlp env(G.group, G.g, s, config);
    pqrl::Rng agent(77);
    const int episodes = 20000;
    double sum = 0.0, sum_sq = 0.0;
    env.reset(1234);
    for (int e = 0; e < episodes; ++e) {
      auto obs = env.reset();
      double ret = 0.0, discount = 1.0;
      for (;;) {
        const long x = NTL::conv<long>(obs.x);
        const int action =
            pqrl::bernoulli(agent, prob_plus(x)) ? envs::action_plus_one : envs::action_minus_one;
        const auto step = env.step(action);
        ret += discount * step.reward;
        discount *= gamma;
        if (step.done()) break;
        obs = step.observation;
      }
      sum += ret;
      sum_sq += ret * ret;
    }
    const double mean = sum / episodes;
    const double sd = std::sqrt(sum_sq / episodes - mean * mean);
    EXPECT_NEAR(mean, exact.initial_value, 5.0 * sd / std::sqrt(episodes)) << "delta " << delta;
  }
}

}  // namespace
