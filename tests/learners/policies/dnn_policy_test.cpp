#include "pqrl/learners/policies/dnn_policy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using pqrl::Rng;
using pqrl::learners::policies::Activation;
using pqrl::learners::policies::DnnConfig;
using pqrl::learners::policies::DnnPolicy;
using ::testing::HasSubstr;

Eigen::VectorXd random_input(Rng& rng, Eigen::Index n) {
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s[i] = pqrl::uniform(rng, -2.0, 2.0);
  return s;
}

TEST(DnnPolicy, ParameterCountOfThePapersNetwork) {
  // 2 inputs, 4 hidden layers of 16, 2 actions: (2+1)·16 + 3·(16+1)·16 + (16+1)·2, by hand.
  const DnnConfig config{2, {16, 16, 16, 16}, 2, Activation::relu, 1.0};
  EXPECT_EQ(pqrl::learners::policies::dnn_num_parameters(config), 48 + 816 + 34);
  Rng rng(1);
  DnnPolicy policy(config, rng);
  EXPECT_EQ(policy.num_parameters(), 898);
  ASSERT_EQ(policy.parameter_groups().size(), 1u);
  EXPECT_EQ(policy.parameter_groups()[0].name, "weights");
  EXPECT_EQ(policy.parameter_groups()[0].size, 898);
}

TEST(DnnPolicy, LinearPolicyFollowsTheDocumentedLayout) {
  // No hidden layer: z = W s + b with W (3×2) column-major then b.
  Rng rng(2);
  DnnPolicy policy(DnnConfig{2, {}, 3, Activation::tanh, 0.5}, rng);
  Eigen::VectorXd p(9);
  p << 1, 2, 3, 4, 5, 6, 0.1, 0.2, 0.3;  // W = [[1,4],[2,5],[3,6]], b = (0.1, 0.2, 0.3)
  policy.set_parameters(p);
  Eigen::VectorXd s(2);
  s << 0.5, -1.0;
  const Eigen::VectorXd z = policy.logits(s);
  EXPECT_DOUBLE_EQ(z[0], 0.5 * 1 - 4 + 0.1);
  EXPECT_DOUBLE_EQ(z[1], 0.5 * 2 - 5 + 0.2);
  EXPECT_DOUBLE_EQ(z[2], 0.5 * 3 - 6 + 0.3);
  Eigen::VectorXd probs;
  policy.probabilities(s, probs);
  double norm = 0.0;
  for (int a = 0; a < 3; ++a) norm += std::exp(0.5 * z[a]);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(probs[a], std::exp(0.5 * z[a]) / norm, 1e-15);
}

TEST(DnnPolicy, HiddenLayersApplyTheActivation) {
  // One hidden unit, hand-evaluated: h = f(w1·s + b1), z = (w2a·h + b2a, w2b·h + b2b).
  for (Activation act : {Activation::relu, Activation::tanh}) {
    Rng rng(3);
    DnnPolicy policy(DnnConfig{1, {1}, 2, act, 1.0}, rng);
    Eigen::VectorXd p(6);
    p << -2.0, 0.5, 3.0, -1.0, 0.25, 0.75;  // w1, b1, W2 = (3, -1), b2 = (0.25, 0.75)
    policy.set_parameters(p);
    Eigen::VectorXd s(1);
    s << 0.4;
    const double pre = -2.0 * 0.4 + 0.5;  // -0.3
    const double h = act == Activation::relu ? 0.0 : std::tanh(pre);
    const Eigen::VectorXd z = policy.logits(s);
    EXPECT_DOUBLE_EQ(z[0], 3.0 * h + 0.25);
    EXPECT_DOUBLE_EQ(z[1], -1.0 * h + 0.75);
  }
}

void expect_gradient_matches_finite_differences(Activation act, double beta) {
  Rng rng(11);
  DnnPolicy policy(DnnConfig{3, {5, 4}, 3, act, beta}, rng);
  // Non-zero biases so ReLU units sit away from their kink.
  Eigen::VectorXd p = policy.parameters();
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += pqrl::uniform(rng, -0.3, 0.3);
  policy.set_parameters(p);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd s = random_input(rng, 3);
    for (int a = 0; a < 3; ++a) {
      Eigen::VectorXd grad;
      const double logp = policy.grad_log_prob(s, a, grad);
      Eigen::VectorXd probs;
      policy.probabilities(s, probs);
      EXPECT_NEAR(logp, std::log(probs[a]), 1e-12);
      const double h = 1e-6;
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        Eigen::VectorXd q = p;
        q[i] += h;
        policy.set_parameters(q);
        policy.probabilities(s, probs);
        const double up = std::log(probs[a]);
        q[i] -= 2 * h;
        policy.set_parameters(q);
        policy.probabilities(s, probs);
        const double down = std::log(probs[a]);
        policy.set_parameters(p);
        EXPECT_NEAR(grad[i], (up - down) / (2 * h), 1e-6) << "parameter " << i << " action " << a;
      }
    }
  }
}

TEST(DnnPolicy, GradientMatchesFiniteDifferencesTanh) {
  expect_gradient_matches_finite_differences(Activation::tanh, 1.0);
}

TEST(DnnPolicy, GradientMatchesFiniteDifferencesReluWithBeta) {
  expect_gradient_matches_finite_differences(Activation::relu, 1.7);
}

TEST(DnnPolicy, LargeBetaStaysFiniteAndNormalised) {
  Rng rng(5);
  DnnPolicy policy(DnnConfig{2, {8}, 3, Activation::relu, 1.0}, rng);
  policy.set_beta(1e4);
  const Eigen::VectorXd s = random_input(rng, 2);
  Eigen::VectorXd probs;
  policy.probabilities(s, probs);
  EXPECT_TRUE(probs.allFinite());
  EXPECT_NEAR(probs.sum(), 1.0, 1e-12);
  Eigen::Index best = 0;
  policy.logits(s).maxCoeff(&best);
  Eigen::VectorXd grad;
  const double logp = policy.grad_log_prob(s, static_cast<int>(best), grad);
  EXPECT_TRUE(grad.allFinite());
  EXPECT_LE(logp, 0.0);
}

TEST(DnnPolicy, SameSeedSameInitialisationAndGlorotBounds) {
  Rng a(42), b(42), c(43);
  const DnnConfig config{4, {16, 16}, 2, Activation::relu, 1.0};
  DnnPolicy pa(config, a), pb(config, b), pc(config, c);
  EXPECT_EQ(pa.parameters(), pb.parameters());
  EXPECT_NE(pa.parameters(), pc.parameters());
  // First layer: 16×4 weights within ±√(6/20), then 16 zero biases.
  const double limit = std::sqrt(6.0 / 20.0);
  EXPECT_LE(pa.parameters().head(64).cwiseAbs().maxCoeff(), limit);
  EXPECT_GT(pa.parameters().head(64).cwiseAbs().maxCoeff(), 0.5 * limit);
  EXPECT_EQ(pa.parameters().segment(64, 16), Eigen::VectorXd::Zero(16));
}

TEST(DnnPolicy, CloneIsIndependent) {
  Rng rng(6);
  DnnPolicy policy(DnnConfig{2, {4}, 2, Activation::tanh, 1.0}, rng);
  auto copy = policy.clone();
  EXPECT_EQ(copy->parameters(), policy.parameters());
  Eigen::VectorXd p = policy.parameters();
  p.setConstant(0.1);
  copy->set_parameters(p);
  EXPECT_NE(copy->parameters(), policy.parameters());
}

TEST(DnnPolicy, ErrorsNameTheFunctionAndValue) {
  Rng rng(7);
  DnnPolicy policy(DnnConfig{2, {4}, 2, Activation::relu, 1.0}, rng);
  Eigen::VectorXd grad, probs;
  Eigen::VectorXd s3 = Eigen::VectorXd::Zero(3);
  try {
    policy.probabilities(s3, probs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("DNN policy: input of length 3, expected 2"));
  }
  try {
    policy.grad_log_prob(Eigen::VectorXd::Zero(2), 2, grad);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("action 2 outside [0, 2)"));
  }
  try {
    policy.set_parameters(Eigen::VectorXd::Zero(5));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("5 parameters, expected 22"));
  }
  EXPECT_THROW(policy.set_beta(0.0), std::invalid_argument);
  EXPECT_THROW(DnnPolicy(DnnConfig{2, {0}, 2, Activation::relu, 1.0}, rng), std::invalid_argument);
  EXPECT_THROW(DnnPolicy(DnnConfig{2, {4}, 1, Activation::relu, 1.0}, rng), std::invalid_argument);
  try {
    pqrl::learners::policies::parse_activation("sigmoid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'sigmoid'"));
  }
}

TEST(DnnPolicy, ShapesBeyondTheLimitsAreRefusedBeforeAllocating) {
  Rng rng(1);
  EXPECT_THAT(
      [&] {
        DnnPolicy(DnnConfig{4, {16, 1000000}, 2, Activation::relu, 1.0}, rng);
      },
      ::testing::ThrowsMessage<std::invalid_argument>(
          HasSubstr("DNN policy: hidden width 1000000 above the limit 4096")));
  EXPECT_THAT(
      [&] {
        DnnPolicy(DnnConfig{4, std::vector<int>(33, 2), 2, Activation::relu, 1.0}, rng);
      },
      ::testing::ThrowsMessage<std::invalid_argument>(
          HasSubstr("33 hidden layers, above the limit 32")));
  EXPECT_NO_THROW(DnnPolicy(DnnConfig{4, {4096}, 2, Activation::relu, 1.0}, rng));
}

}  // namespace
