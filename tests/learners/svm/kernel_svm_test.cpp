#include "pqrl/learners/svm/kernel_svm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pqrl/core/random.hpp"

namespace {

namespace svm = pqrl::learners::svm;

// An RBF Gram matrix of `n` random points in R³ and random labels with both classes.
struct Problem {
  Eigen::MatrixXd gram;
  std::vector<int> labels;
};

Problem random_problem(int n, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  Eigen::MatrixXd x(n, 3);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) x(i, d) = pqrl::standard_normal(rng);
  Problem p;
  p.gram.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.gram(i, j) = std::exp(-0.5 * (x.row(i) - x.row(j)).squaredNorm());
  for (int i = 0; i < n; ++i)
    p.labels.push_back(i < 2 ? (i == 0 ? 1 : -1) : (pqrl::bernoulli(rng, 0.5) ? 1 : -1));
  return p;
}

TEST(Smo, HandSolvedOneDimensionalProblem) {
  // x = −1 (−1), 1 (+1), 2 (+1), linear kernel: the hard margin is w = 1, b = 0, with
  // support vectors ±1 at α = 1/2 (w = Σ α y x), objective ‖w‖²/2 − Σα = −1/2.
  const Eigen::Vector3d x(-1, 1, 2);
  const Eigen::MatrixXd gram = x * x.transpose();
  svm::SmoConfig config;
  config.c = 100;
  config.tolerance = 1e-10;
  const auto s = svm::train_smo(gram, {-1, 1, 1}, config);
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(s.alpha[0], 0.5, 1e-9);
  EXPECT_NEAR(s.alpha[1], 0.5, 1e-9);
  EXPECT_NEAR(s.alpha[2], 0.0, 1e-12);
  EXPECT_NEAR(s.bias, 0.0, 1e-9);
  EXPECT_NEAR(s.objective, -0.5, 1e-9);
  EXPECT_EQ(s.support_vectors, 2u);
  // With C = 1/4 both support vectors sit at the bound: α = (1/4, 1/4, 0) is optimal
  // (Σ y α = 0 forces α₂ + α₃ = α₁ ≤ 1/4, and α₃ = 0 has the least ‖w‖).
  config.c = 0.25;
  const auto bounded = svm::train_smo(gram, {-1, 1, 1}, config);
  EXPECT_NEAR(bounded.alpha[0], 0.25, 1e-9);
  EXPECT_NEAR(bounded.alpha[1], 0.25, 1e-9);
  EXPECT_NEAR(bounded.alpha[2], 0.0, 1e-9);
}

// The dual's minimum by brute force over a grid of the feasible set (the last α fixed
// by Σ y α = 0), refined once around the best grid point.
double brute_force_minimum(const Problem& p, double c) {
  const int n = static_cast<int>(p.labels.size());
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_alpha;
  auto search = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int steps) {
    std::vector<int> index(static_cast<std::size_t>(n - 1), 0);
    Eigen::VectorXd a(n);
    for (;;) {
      double s = 0.0;
      for (int d = 0; d < n - 1; ++d) {
        a[d] = lo[d] + (hi[d] - lo[d]) * index[static_cast<std::size_t>(d)] / steps;
        s += p.labels[static_cast<std::size_t>(d)] * a[d];
      }
      a[n - 1] = -s * p.labels[static_cast<std::size_t>(n - 1)];
      if (a[n - 1] >= 0.0 && a[n - 1] <= c) {
        const double v = svm::dual_objective(p.gram, p.labels, a);
        if (v < best) {
          best = v;
          best_alpha = a;
        }
      }
      int d = 0;
      while (d < n - 1 && ++index[static_cast<std::size_t>(d)] > steps)
        index[static_cast<std::size_t>(d++)] = 0;
      if (d == n - 1) break;
    }
  };
  const int steps = n == 3 ? 600 : 120;
  search(Eigen::VectorXd::Zero(n - 1), Eigen::VectorXd::Constant(n - 1, c), steps);
  const Eigen::VectorXd centre = best_alpha.head(n - 1);
  const double w = 2.0 * c / steps;
  search((centre.array() - w).cwiseMax(0.0), (centre.array() + w).cwiseMin(c), steps);
  return best;
}

TEST(Smo, MatchesABruteForceQpOnThreeAndFourPoints) {
  for (int n : {3, 4}) {
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
      for (double c : {0.3, 3.0}) {
        const Problem p = random_problem(n, 100 * n + seed);
        svm::SmoConfig config;
        config.c = c;
        config.tolerance = 1e-10;
        const auto s = svm::train_smo(p.gram, p.labels, config);
        const double brute = brute_force_minimum(p, c);
        // SMO's optimum is never above a feasible grid point, and the refined grid
        // comes within its resolution of it.
        EXPECT_LE(s.objective, brute + 1e-12) << n << " " << seed << " " << c;
        EXPECT_GE(s.objective, brute - 1e-4 * std::max(1.0, std::fabs(brute)))
            << n << " " << seed << " " << c;
      }
    }
  }
}

TEST(Smo, KktConditionsHoldOnRandomProblems) {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    for (double c : {0.1, 1.0, 10.0}) {
      const Problem p = random_problem(40, seed);
      svm::SmoConfig config;
      config.c = c;
      config.tolerance = 1e-7;
      const auto s = svm::train_smo(p.gram, p.labels, config);
      ASSERT_TRUE(s.converged);
      double balance = 0.0;
      for (int i = 0; i < 40; ++i) {
        const double a = s.alpha[i];
        const int y = p.labels[static_cast<std::size_t>(i)];
        ASSERT_GE(a, 0.0);
        ASSERT_LE(a, c);
        balance += y * a;
        double f = s.bias;
        for (int j = 0; j < 40; ++j)
          f += s.alpha[j] * p.labels[static_cast<std::size_t>(j)] * p.gram(j, i);
        const double margin = y * f;
        constexpr double tol = 1e-5;
        if (a <= 0.0) {
          EXPECT_GE(margin, 1 - tol) << seed << " " << c << " " << i;
        }
        if (a >= c) {
          EXPECT_LE(margin, 1 + tol) << seed << " " << c << " " << i;
        }
        if (a > 0.0 && a < c) {
          EXPECT_NEAR(margin, 1.0, tol) << seed << " " << c << " " << i;
        }
      }
      EXPECT_NEAR(balance, 0.0, 1e-10);
    }
  }
}

TEST(Smo, BadInputsNameTheValue) {
  const Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(svm::train_smo(gram, {1, 1}, {}), std::invalid_argument);
  EXPECT_THROW(svm::train_smo(gram, {1}, {}), std::invalid_argument);
  svm::SmoConfig config;
  config.c = -2.5;
  try {
    svm::train_smo(gram, {1, -1}, config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("-2.5"));
  }
  try {
    svm::train_smo(gram, {1, 3}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("label 3"));
  }
}

TEST(PsdRepair, HandComputedTwoByTwo) {
  // [[1, 2], [2, 1]] has eigenvalues 3 on (1, 1)/√2 and −1 on (1, −1)/√2.
  Eigen::Matrix2d k;
  k << 1, 2, 2, 1;
  const auto clip = svm::repair_psd(k, svm::PsdRepair::clip);
  EXPECT_NEAR(clip.min_eigenvalue_before, -1.0, 1e-14);
  EXPECT_TRUE(clip.gram.isApprox((Eigen::Matrix2d() << 1.5, 1.5, 1.5, 1.5).finished(), 1e-14));
  EXPECT_NEAR(clip.frobenius_change, 1.0, 1e-14);
  const auto shift = svm::repair_psd(k, svm::PsdRepair::shift);
  EXPECT_TRUE(shift.gram.isApprox((Eigen::Matrix2d() << 2, 2, 2, 2).finished(), 1e-14));
  EXPECT_NEAR(shift.min_eigenvalue_after, 0.0, 1e-14);
  EXPECT_EQ(svm::repair_psd(k, svm::PsdRepair::none).gram, Eigen::MatrixXd(k));
  EXPECT_EQ(svm::parse_psd_repair("shift"), svm::PsdRepair::shift);
  EXPECT_THROW(svm::parse_psd_repair("project"), std::invalid_argument);
}

TEST(PsdRepair, ClipIsTheNearestPsdMatrixInFrobeniusNorm) {
  pqrl::Rng rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixXd a(6, 6);
    for (int i = 0; i < 36; ++i) a.data()[i] = pqrl::standard_normal(rng);
    const Eigen::MatrixXd k = (a + a.transpose()) / 2;
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues();
    const auto clip = svm::repair_psd(k, svm::PsdRepair::clip);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(clip.gram).eigenvalues().minCoeff(),
              -1e-12);
    // ‖K − P‖_F = sqrt(Σ_{λ<0} λ²), and no PSD matrix is nearer: not the shift, not
    // random PSD perturbations of the projection.
    EXPECT_NEAR(clip.frobenius_change, lambda.cwiseMin(0.0).norm(), 1e-12);
    EXPECT_LE(clip.frobenius_change, svm::repair_psd(k, svm::PsdRepair::shift).frobenius_change);
    for (int r = 0; r < 200; ++r) {
      Eigen::VectorXd v(6);
      for (int i = 0; i < 6; ++i) v[i] = pqrl::standard_normal(rng);
      const Eigen::MatrixXd other = clip.gram + 0.05 * v * v.transpose();
      EXPECT_LE(clip.frobenius_change, (other - k).norm() + 1e-12);
    }
  }
}

}  // namespace
