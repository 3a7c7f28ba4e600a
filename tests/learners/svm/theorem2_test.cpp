#include "pqrl/learners/svm/theorem2.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

namespace svm = pqrl::learners::svm;

const svm::Condition& find(const svm::ParameterSet& set, const std::string& name) {
  for (const auto& c : set.conditions) {
    if (c.name == name) return c;
  }
  throw std::logic_error("no condition " + name);
}

// Hand computation for n = 16, ε = 0.1, δ = 0.5 (log_16 8/δ = log_16 16 = 1):
//  Lemma 7: c = 1, t = 3, R = 4·16^8/0.5 = 2^35, k = 16 − 3·4 = 4, |X| = 16.
TEST(Theorem2, Lemma7HandComputed) {
  const auto set = svm::lemma7({16, 0.1, 0.5});
  EXPECT_NEAR(set.c, 1.0, 1e-12);
  EXPECT_NEAR(set.t, 3.0, 1e-12);
  EXPECT_NEAR(set.shots, 34359738368.0, 1e-3);
  EXPECT_EQ(set.k, 4);
  EXPECT_EQ(set.train_size, 16.0);
  EXPECT_DOUBLE_EQ(set.delta_min, 1.0 / 2048);  // 2^{k+1-n}
  EXPECT_DOUBLE_EQ(set.delta_max, 1.0 / 1024);
  EXPECT_TRUE(set.all_hold);
}

//  Lemma 8: log(0.25)/log(0.8) = 6.2126 → |X| = 7, c = log_16 6.2126 = 0.65880.
TEST(Theorem2, Lemma8HandComputed) {
  const auto set = svm::lemma8({16, 0.1, 0.5});
  EXPECT_EQ(set.train_size, 7.0);
  EXPECT_NEAR(set.c, 0.6587974, 1e-6);
  EXPECT_TRUE(set.all_hold);
}

TEST(Theorem2, Corollary1TakesTheLargerExponent) {
  const auto set = svm::corollary1({16, 0.1, 0.5});
  EXPECT_NEAR(set.c, 1.0, 1e-12);  // max(1, 0.6588)
  EXPECT_NEAR(set.t, 3.0, 1e-12);
  EXPECT_TRUE(set.all_hold);
  // With a tighter ε Lemma 8 takes over: log(0.25)/log(0.98) = 68.62 > 16.
  const auto tight = svm::corollary1({16, 0.01, 0.5});
  EXPECT_NEAR(tight.c, std::log(std::log(0.25) / std::log(0.98)) / std::log(16.0), 1e-12);
  EXPECT_NEAR(tight.t, 3.0 * tight.c, 1e-12);
}

//  Theorem 2: t = max(3, log_16 160 = 1.8305) = 3; Lemma 8 at n^-t = 1/4096 gives
//  log(0.25)/log(1 − 2/4096) = 2838.44, c = max(1, 2.86772) = 2.86772;
//  R = max(4·16^{2(5.86772)}/0.5 = 1.0814e15, 128000); k = 4.
TEST(Theorem2, AsStatedHandComputedAndJointlyUnsatisfiable) {
  const auto set = svm::theorem2_as_stated({16, 0.1, 0.5});
  EXPECT_NEAR(set.t, 3.0, 1e-12);
  EXPECT_NEAR(set.c, 2.8677203, 1e-6);
  EXPECT_EQ(set.train_size, 2839.0);
  EXPECT_NEAR(set.shots / 1.0813557650e15, 1.0, 1e-8);
  EXPECT_EQ(set.k, 4);
  EXPECT_TRUE(find(set, "theorem2.t>=max").holds);
  EXPECT_TRUE(find(set, "theorem2.c>=max").holds);
  EXPECT_TRUE(find(set, "lemma8.at_eps'=n^-t").holds);
  // Lemma 7 is what breaks: t = 3 < 3c = 8.6.
  EXPECT_FALSE(find(set, "lemma7.t>=3c").holds);
  EXPECT_FALSE(find(set, "lemma7.union_bound").holds);
  EXPECT_FALSE(set.all_hold);

  const auto report = svm::theorem2_report({16, 0.1, 0.5});
  EXPECT_FALSE(report.jointly_satisfiable);
  EXPECT_THAT(report.binding, ::testing::HasSubstr("lemma7.t>=3c"));
  EXPECT_THAT(report.explanation, ::testing::HasSubstr("lemma7.t>=3c"));
}

TEST(Theorem2, NeverJointlySatisfiableOverAGridOfInputs) {
  for (long n : {8L, 16L, 64L, 256L, 2048L}) {
    for (double eps : {0.01, 0.1, 0.4}) {
      for (double delta : {0.01, 0.3, 0.9}) {
        EXPECT_FALSE(svm::theorem2_report({n, eps, delta}).jointly_satisfiable)
            << n << " " << eps << " " << delta;
      }
    }
  }
}

TEST(Theorem2, SmallNCannotEvenFitK) {
  // n = 16, δ = 0.1: t ≥ 3 log_16 80 = 4.74 gives k = floor(16 − 18.96) < 1.
  const auto set = svm::theorem2_as_stated({16, 0.05, 0.1});
  EXPECT_NEAR(set.t, 3.0 * std::log(80.0) / std::log(16.0), 1e-12);
  EXPECT_FALSE(set.valid_k);
  EXPECT_FALSE(set.all_hold);
}

//  Proposed for n = 16, ε = 0.1, δ = 0.5: k = floor(13 + log2 0.1) = 9, Δ ∈ [1/64, 1/32),
//  |X| = 4·ceil(log(0.25)/log(0.95)) = 4·28 = 112, R = ceil(16·64²/0.1) = 655360.
TEST(Theorem2, ProposedHandComputed) {
  const auto set = svm::proposed({16, 0.1, 0.5});
  EXPECT_EQ(set.k, 9);
  EXPECT_TRUE(set.valid_k);
  EXPECT_DOUBLE_EQ(set.delta_min, 1.0 / 64);
  EXPECT_DOUBLE_EQ(set.delta_max, 1.0 / 32);
  EXPECT_EQ(set.train_size, 112.0);
  EXPECT_EQ(set.shots, 655360.0);
  EXPECT_NEAR(set.t, 7.0 / 4.0, 1e-12);
  EXPECT_TRUE(set.all_hold);
}

TEST(Theorem2, BadInputsNameTheValue) {
  try {
    svm::theorem2_report({16, 0.7, 0.1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("epsilon 0.7"));
  }
  EXPECT_THROW(svm::theorem2_report({1, 0.1, 0.1}), std::invalid_argument);
  EXPECT_THROW(svm::theorem2_report({16, 0.1, 1.0}), std::invalid_argument);
}

}  // namespace
