// The number of classifiers of the majority vote (Appendix I.2: M = O(log 1/δ′)),
// against the binomial tail summed independently here and Hoeffding's closed form.
#include "pqrl/learners/agents/boosting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

namespace agents = pqrl::learners::agents;

// P[Binomial(m, p) ≤ (m − 1)/2] by the textbook sum with exact binomial coefficients
// (m small enough for doubles).
double tail(int m, double p) {
  double sum = 0.0;
  for (int j = 0; j <= (m - 1) / 2; ++j) {
    double choose = 1.0;
    for (int i = 0; i < j; ++i) choose = choose * (m - i) / (i + 1);
    sum += choose * std::pow(p, j) * std::pow(1.0 - p, m - j);
  }
  return sum;
}

TEST(BoostingVotes, FollowTheBinomialTailAtSeveralDeltaPrimes) {
  // Hand values at the lemma's p = 2/3: one vote fails w.p. 1/3, three w.p. 7/27.
  EXPECT_NEAR(agents::majority_failure_probability(1, 2.0 / 3.0), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(agents::majority_failure_probability(3, 2.0 / 3.0), 7.0 / 27.0, 1e-15);
  for (const double p : {2.0 / 3.0, 0.8, 0.95}) {
    for (const double delta : {0.3, 0.1, 0.05, agents::lemma6_boost_delta, 1e-3, 1e-6}) {
      const int m = agents::boosting_votes(p, delta);
      ASSERT_EQ(m % 2, 1);
      EXPECT_LE(tail(m, p), delta * (1 + 1e-12)) << "p " << p << ", delta' " << delta;
      if (m > 1) {
        EXPECT_GT(tail(m - 2, p), delta) << "p " << p << ", delta' " << delta;
      }
      EXPECT_NEAR(agents::majority_failure_probability(m, p), tail(m, p), 1e-12);
      // Hoeffding's M suffices and is never smaller; at p = 2/3 it is 18·ln(1/δ′).
      const int h = agents::hoeffding_votes(p, delta);
      EXPECT_GE(h, m);
      EXPECT_LE(tail(h, p), delta);
      if (p == 2.0 / 3.0) {
        EXPECT_NEAR(h, 18.0 * std::log(1.0 / delta), 2.0);
      }
    }
  }
  // The defaults of the separation: Lemma 6's δ′ = 1/99 needs 47 votes at p = 2/3 and
  // 3 at p = 0.95 (the per-classifier δ = 0.05 the experiment asks Theorem 2 for).
  EXPECT_EQ(agents::boosting_votes(2.0 / 3.0, agents::lemma6_boost_delta), 47);
  EXPECT_EQ(agents::boosting_votes(0.95, agents::lemma6_boost_delta), 3);
  // M grows like log(1/δ′): each factor 10 in δ′ adds about the same number of votes.
  const int m3 = agents::boosting_votes(2.0 / 3.0, 1e-3),
            m6 = agents::boosting_votes(2.0 / 3.0, 1e-6);
  const int m9 = agents::boosting_votes(2.0 / 3.0, 1e-9);
  EXPECT_NEAR(static_cast<double>(m9 - m6), static_cast<double>(m6 - m3), 0.25 * (m6 - m3));
}

TEST(BoostingVotes, RefuseValuesOutsideTheirDomain) {
  EXPECT_THROW(agents::boosting_votes(0.5, 0.1), std::invalid_argument);
  EXPECT_THROW(agents::boosting_votes(0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(agents::boosting_votes(0.9, 1.0), std::invalid_argument);
  EXPECT_THROW(agents::majority_failure_probability(2, 0.9), std::invalid_argument);
  EXPECT_THROW(agents::hoeffding_votes(0.5000001, 1e-300), std::invalid_argument);
}

}  // namespace
