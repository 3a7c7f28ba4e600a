#include "pqrl/learners/rl/baseline.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/core/random.hpp"

namespace {

using pqrl::learners::rl::LinearBaseline;

TEST(LinearBaseline, FeaturesAreTheDocumentedOnes) {
  LinearBaseline b(2);
  Eigen::VectorXd s(2);
  s << 0.5, -2.0;
  Eigen::VectorXd phi;
  b.features(s, 50, phi);
  Eigen::VectorXd expected(8);
  expected << 0.5, -2.0, 0.25, 4.0, 0.5, 0.25, 0.125, 1.0;
  EXPECT_EQ(phi, expected);
  EXPECT_EQ(b.predict(s, 50), 0.0);  // zero before the first fit
}

TEST(LinearBaseline, FitRecoversAnExactLinearTarget) {
  pqrl::Rng rng(4);
  LinearBaseline b(2);
  Eigen::VectorXd truth(8);
  truth << 1.0, -0.5, 0.25, 2.0, -1.0, 0.5, 0.1, 3.0;
  Eigen::MatrixXd x(200, 8);
  Eigen::VectorXd y(200);
  Eigen::VectorXd phi;
  for (int r = 0; r < 200; ++r) {
    Eigen::VectorXd s(2);
    s << pqrl::uniform(rng, -1, 1), pqrl::uniform(rng, -1, 1);
    b.features(s, r, phi);
    x.row(r) = phi.transpose();
    y[r] = truth.dot(phi);
  }
  b.fit(x, y);
  EXPECT_LT((b.coefficients() - truth).cwiseAbs().maxCoeff(), 1e-3);
  Eigen::VectorXd s(2);
  s << 0.3, 0.7;
  b.features(s, 17, phi);
  EXPECT_NEAR(b.predict(s, 17), truth.dot(phi), 1e-4);
}

TEST(LinearBaseline, RejectsBadShapes) {
  EXPECT_THROW(LinearBaseline(0), std::invalid_argument);
  LinearBaseline b(3);
  Eigen::VectorXd phi;
  EXPECT_THROW(b.features(Eigen::VectorXd::Zero(2), 0, phi), std::invalid_argument);
  EXPECT_THROW(b.fit(Eigen::MatrixXd::Zero(4, 5), Eigen::VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(b.set_coefficients(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
