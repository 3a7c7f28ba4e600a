// Lemma 3's precision split and the shots it proposes (learners/policies/shot_precision.hpp),
// checked against hand-computed values and, statistically, against the exact policy:
// at the proposed R the sampled policies keep Lemma 2's total-variation bound, and
// their log-policy gradients Lemma 3's, in all but a fraction δ of seeded repetitions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/shot_precision.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

TEST(Lemma3, PrecisionSplitAndHoeffdingByHand) {
  const PrecisionSplit p = lemma3_precision(0.1, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(p.derivative, 0.1);
  EXPECT_DOUBLE_EQ(p.expectation, 0.1 / (4 * 2.0 * 0.5));
  // R = ⌈2·b²·ln(2m/δ)/t²⌉: b = 1, m = 1, δ = 0.05, t = 0.1 → ⌈200·ln 40⌉ = ⌈737.78⌉.
  EXPECT_EQ(hoeffding_shots(0.1, 1.0, 0.05, 1), 738);
  EXPECT_EQ(hoeffding_shots(0.1, 2.0, 0.05, 1),
            static_cast<long long>(std::ceil(800 * std::log(40.0))));
  EXPECT_DOUBLE_EQ(lemma2_total_variation_bound(1.5, 0.02), 2 * std::sinh(0.06));
  EXPECT_NEAR(lemma2_total_variation_bound(3.0, lemma2_expectation_precision(0.2, 3.0)), 0.2,
              1e-15);
  // At ε′ = ε/(4βD) the rigorous bound is 3βε to first order (the lemma's statement).
  const double beta = 1.0, eps = 1e-4, d = 2.0;
  EXPECT_NEAR(lemma3_gradient_bound(beta, eps, eps / (4 * beta * d), d) / (3 * beta * eps), 1.0,
              1e-3);
  try {
    lemma3_precision(0.1, -1.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("beta = -1 must be finite and > 0"));
  }
  EXPECT_THROW(hoeffding_shots(0.1, 1.0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(hoeffding_shots(1e-12, 1e3, 0.1, 1), std::overflow_error);
}

struct Setup {
  std::unique_ptr<SoftmaxPqcPolicy> policy;
  Eigen::VectorXd s;
};

Setup make_setup(double beta, std::uint64_t seed) {
  PqcModel m = preset_model("cartpole-softmax", 1);
  m.beta = beta;
  pqrl::Rng rng(seed);
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  for (Eigen::Index k = l.w_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, 0.5, 1.5);
  Eigen::VectorXd s(m.qubits);
  for (auto& v : s) v = pqrl::uniform(rng, -1.0, 1.0);
  return {std::make_unique<SoftmaxPqcPolicy>(m, p), s};
}

// Binomial tolerance of an observed failure fraction: δ plus 3 standard deviations.
double tolerance(double delta, int trials) {
  return delta + 3.0 * std::sqrt(delta * (1 - delta) / trials);
}

TEST(Lemma3, ProposalFollowsTheLemmaAndItsUnionBound) {
  auto setup = make_setup(2.0, 3);
  const ShotProposal p = propose_shots(*setup.policy, setup.s, 0.2, 0.1);
  const double w = setup.policy->parameters()[setup.policy->layout().w_offset];
  // CartPole's O_0 = w·Z0Z1Z2Z3 (O_1 = −O_0): ‖O_a‖ = |w|.
  EXPECT_NEAR(p.max_observable_norm, std::abs(w), 1e-15);
  EXPECT_DOUBLE_EQ(p.precision.expectation, 0.2 / (4 * 2.0 * std::abs(w)));
  EXPECT_EQ(p.estimates, 2 + 2 * setup.policy->num_parameters());
  EXPECT_EQ(p.shots_expectations,
            hoeffding_shots(p.precision.expectation, p.max_observable_norm, 0.1, p.estimates));
  EXPECT_EQ(p.shots, std::max(p.shots_expectations, p.shots_derivatives));
  // ε′ ≪ ε: the expectations dominate (the point of Lemma 3's split).
  EXPECT_GT(p.shots_expectations, p.shots_derivatives);
}

TEST(Lemma3, TotalVariationBoundOfLemma2HoldsAtTheProposedShots) {
  for (const double beta : {1.0, 2.0}) {
    auto setup = make_setup(beta, 7);
    SoftmaxPqcPolicy& policy = *setup.policy;
    Eigen::VectorXd exact;
    policy.probabilities(setup.s, exact);
    constexpr double tv = 0.3, delta = 0.1;
    const long long shots = shots_for_total_variation(policy, tv, delta);
    EstimationOptions options;
    options.shots = static_cast<int>(shots);
    policy.set_estimation(options);
    constexpr int trials = 1000;
    int over = 0, over_at_sixteenth = 0;
    pqrl::Rng rng(8);
    for (int t = 0; t < trials; ++t) {
      Eigen::VectorXd pi;
      policy.estimated_probabilities(setup.s, rng, pi);
      if ((pi - exact).cwiseAbs().sum() > tv) ++over;
    }
    EXPECT_LE(static_cast<double>(over) / trials, tolerance(delta, trials)) << beta;
    // The bound is not vacuous: 16 times fewer shots (4 times the error) break it often.
    options.shots = static_cast<int>(std::max(1LL, shots / 16));
    policy.set_estimation(options);
    for (int t = 0; t < trials; ++t) {
      Eigen::VectorXd pi;
      policy.estimated_probabilities(setup.s, rng, pi);
      if ((pi - exact).cwiseAbs().sum() > tv) ++over_at_sixteenth;
    }
    EXPECT_GT(over_at_sixteenth, over) << beta;
  }
}

TEST(Lemma3, SampledPoliciesAndGradientsKeepTheBoundsAtTheProposedShots) {
  auto setup = make_setup(1.0, 13);
  SoftmaxPqcPolicy& policy = *setup.policy;
  Eigen::VectorXd exact_pi, exact_grad;
  policy.probabilities(setup.s, exact_pi);
  policy.grad_log_prob(setup.s, 0, exact_grad);
  constexpr double epsilon = 0.5, delta = 0.1;
  const ShotProposal p = propose_shots(policy, setup.s, epsilon, delta);
  ASSERT_LT(p.shots, 20000);  // keeps the test fast
  EstimationOptions options;
  options.shots = static_cast<int>(p.shots);
  policy.set_estimation(options);
  constexpr int trials = 200;
  int tv_over = 0, grad_over = 0;
  pqrl::Rng rng(14);
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd pi, g;
    policy.estimated_probabilities(setup.s, rng, pi);
    policy.estimated_grad_log_prob(setup.s, 0, rng, g);
    if ((pi - exact_pi).cwiseAbs().sum() > p.total_variation_bound) ++tv_over;
    if ((g - exact_grad).cwiseAbs().maxCoeff() > p.gradient_bound) ++grad_over;
  }
  EXPECT_LE(static_cast<double>(tv_over) / trials, tolerance(delta, trials));
  EXPECT_LE(static_cast<double>(grad_over) / trials, tolerance(delta, trials));
}

}  // namespace
