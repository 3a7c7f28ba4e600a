#include "pqrl/learners/svm/geometry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/dlp/group.hpp"
#include "pqrl/learners/svm/state_vector_engine.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

TEST(CyclicIntersection, EqualsBruteForceCountOnSmallCycles) {
  for (long N = 1; N <= 9; ++N) {
    for (long a = 0; a < N; ++a) {
      for (long b = 0; b < N; ++b) {
        for (long la = 0; la <= N; ++la) {
          for (long lb = 0; lb <= N; ++lb) {
            long count = 0;
            for (long z = 0; z < N; ++z) {
              const bool in_a = (z - a + N) % N < la;
              const bool in_b = (z - b + N) % N < lb;
              count += in_a && in_b;
            }
            ASSERT_EQ(
                svm::cyclic_intersection(BigInt(a), BigInt(la), BigInt(b), BigInt(lb), BigInt(N)),
                count)
                << N << " " << a << " " << la << " " << b << " " << lb;
            ASSERT_EQ(svm::cyclic_intersection(static_cast<std::uint64_t>(a), la, b, lb, N),
                      static_cast<std::uint64_t>(count));
          }
        }
      }
    }
  }
}

TEST(KFromT, HandComputedCases) {
  EXPECT_EQ(svm::k_from_t(16, 1.0), 12);  // 16 − 4
  EXPECT_EQ(svm::k_from_t(20, 2.0), 11);  // 20 − 2·4.3219 = 11.356
  EXPECT_EQ(svm::k_from_t(32, 3.0), 17);  // 32 − 15
  EXPECT_EQ(svm::k_from_t(8, 5.0), 1);    // clamped
  EXPECT_EQ(svm::bits_of_order(BigInt(65536)), 16);
  EXPECT_EQ(svm::bits_of_order(BigInt(65537)), 17);
  EXPECT_THROW(svm::k_from_t(1, 1.0), std::invalid_argument);
  EXPECT_THROW(svm::k_from_t(16, -1.0), std::invalid_argument);
}

TEST(QsvmGeometry, OverlapIsDeltaOrZeroAwayFromBoundaries) {
  // Appendix J: for log x at least 2^k away from the boundaries of [s, s + N/2),
  // |⟨φ(x)|φ_s⟩|² is Δ (label +1) or 0 (label −1).
  const svm::QsvmGeometry geo(BigInt(1018), 6);
  EXPECT_DOUBLE_EQ(geo.delta(), 128.0 / 1018.0);
  const BigInt s(900);
  for (long d = 0; d < 1018; ++d) {
    const BigInt log_x((900 + d) % 1018);
    const double ov = geo.overlap(log_x, s);
    if (d <= 509 - 64) {
      EXPECT_DOUBLE_EQ(ov, geo.delta()) << d;
    }
    if (d >= 509 && d <= 1018 - 64) {
      EXPECT_EQ(ov, 0.0) << d;
    }
  }
  EXPECT_EQ(geo.min_positive_intersection(), 46);  // ceil(64/√2) = ceil(45.25)
}

TEST(QsvmGeometry, NoiselessAccuracyEqualsBruteForceCount) {
  const long N = 502;
  const svm::QsvmGeometry geo(BigInt(N), 5);
  for (long s : {0L, 17L, 250L, 501L}) {
    for (long sp = 0; sp < N; sp += 7) {
      long agree = 0;
      for (long y = 0; y < N; ++y) {
        const int truth = (y - s + N) % N < N / 2 ? +1 : -1;
        agree += geo.noiseless_label(BigInt(y), BigInt(sp)) == truth;
      }
      ASSERT_NEAR(geo.noiseless_accuracy(BigInt(sp), BigInt(s)), static_cast<double>(agree) / N,
                  1e-15)
          << s << " " << sp;
    }
  }
  // At s' = s the noiseless classifier errs on exactly 2^k − 1 points (about Δ/2 of the
  // mass): 2^k − m_k left of s, m_k − 1 left of s + N/2 (m_k = ceil(2^k/√2) = 23).
  EXPECT_NEAR(geo.noiseless_accuracy(BigInt(3), BigInt(3)), 1.0 - 31.0 / N, 1e-15);
}

TEST(QsvmGeometry, BadInputsNameTheValue) {
  EXPECT_THROW(svm::QsvmGeometry(BigInt(21), 1), std::invalid_argument);
  EXPECT_THROW(svm::QsvmGeometry(BigInt(22), 0), std::invalid_argument);
  try {
    svm::QsvmGeometry(BigInt(22), 4);  // 16 > 11
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("k 4"));
  }
}

// The two engines agree exactly for every (x, s') on several small primes: the
// support counts equal |I|, the overlaps agree to rounding, the labels exactly.
TEST(OverlapEngines, StateVectorEqualsAnalyticForEveryPair) {
  for (long p : {23L, 47L, 83L, 107L, 263L}) {
    const pqrl::dlp::Group group{BigInt(p)};
    const BigInt g = group.smallest_generator();
    const long n = svm::bits_of_order(BigInt(p - 1));
    for (double t : {0.5, 1.0}) {
      const long k = std::min(svm::k_from_t(n, t), n - 2);
      const svm::QsvmGeometry geo(BigInt(p - 1), k);
      const svm::StateVectorEngine engine(BigInt(p), g, k);
      // log table by walking powers of g (independent of the dlp solvers).
      std::vector<long> element_of_log(static_cast<std::size_t>(p - 1));
      long x = 1;
      for (long y = 0; y < p - 1; ++y) {
        element_of_log[static_cast<std::size_t>(y)] = x;
        x = x * NTL::conv<long>(g) % p;
      }
      std::vector<svm::SparseState> features, variationals;
      for (long y = 0; y < p - 1; ++y) {
        features.push_back(
            engine.feature_state(BigInt(element_of_log[static_cast<std::size_t>(y)])));
        variationals.push_back(
            engine.variational_state(BigInt(element_of_log[static_cast<std::size_t>(y)])));
        ASSERT_NEAR(features.back().norm_squared(), 1.0, 1e-12);
        ASSERT_NEAR(variationals.back().norm_squared(), 1.0, 1e-12);
      }
      for (long b = 0; b < p - 1; ++b) {
        const auto support =
            engine.variational_support(element_of_log[static_cast<std::size_t>(b)]);
        const auto& var = variationals[static_cast<std::size_t>(b)];
        for (long a = 0; a < p - 1; ++a) {
          const auto& phi = features[static_cast<std::size_t>(a)];
          const BigInt I = geo.intersection(BigInt(a), BigInt(b));
          ASSERT_EQ(BigInt(svm::common_support(phi, var)), I)
              << "p " << p << " a " << a << " b " << b;
          ASSERT_EQ(
              BigInt(engine.common_support(element_of_log[static_cast<std::size_t>(a)], support)),
              I);
          const double amp = svm::inner_product(phi, var);
          ASSERT_NEAR(amp * amp, geo.overlap(BigInt(a), BigInt(b)), 1e-14);
          const int from_vector = amp * amp / geo.delta() >= 0.5 ? +1 : -1;
          ASSERT_EQ(from_vector, geo.noiseless_label(BigInt(a), BigInt(b)));
        }
      }
    }
  }
}

TEST(OverlapEngines, StateVectorEngineRejectsLargeGroups) {
  EXPECT_THROW(svm::StateVectorEngine(BigInt(2097169), BigInt(2), 3), std::invalid_argument);
  EXPECT_THROW(svm::StateVectorEngine(BigInt(23), BigInt(5), 4), std::invalid_argument);
}

TEST(QsvmGeometry, WorksForLargeOrders) {
  // 2^200 + 2 style order (even, large): full overlaps are exactly Δ.
  const BigInt N = NTL::power2_ZZ(200) + 2;
  const svm::QsvmGeometry geo(N, 150);
  EXPECT_NEAR(geo.delta(), std::ldexp(1.0, -49), 1e-30);
  EXPECT_DOUBLE_EQ(geo.overlap(BigInt(5), BigInt(5)), geo.delta());
  EXPECT_EQ(geo.overlap(N / 2 + 10, BigInt(0)), 0.0);
  EXPECT_EQ(geo.noiseless_label(N / 2 - 1, BigInt(0)), -1);  // right boundary: |I| = 1
}

}  // namespace
