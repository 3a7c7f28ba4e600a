// Finite-shot policies (Lemmas 2 and 3 of the supplementary). Lemma 2: with
// expectations estimated to additive error ε, TV(π, π~) = Σ_a|π~ - π| ≤ 2 sinh(2βε);
// checked trial by trial with the realised ε, and with ε from Hoeffding's bound for
// R shots at confidence 1 - δ. Lemma 3: the shot-estimated ∇log π converges to the
// exact one as R grows, at the 1/√R rate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/learners/policies/pqc_policy.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

struct Setup {
  std::unique_ptr<PqcPolicy> policy;
  Eigen::VectorXd s;
};

Setup make_setup(const char* preset, int depth, double beta, std::uint64_t seed) {
  PqcModel m = preset_model(preset, depth);
  m.beta = beta;
  pqrl::Rng rng(seed);
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  for (Eigen::Index k = l.w_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, 0.5, 1.5);
  Eigen::VectorXd s(m.qubits);
  for (auto& v : s) v = pqrl::uniform(rng, -1.0, 1.0);
  return {make_pqc_policy(m, p), s};
}

double max_weight(const PqcPolicy& policy) {
  const PqcLayout& l = policy.layout();
  return policy.parameters().segment(l.w_offset, l.w_size).cwiseAbs().maxCoeff();
}

TEST(Lemma2, TotalVariationIsBoundedByTwoSinhTwoBetaEpsilon) {
  for (const double beta : {1.0, 4.0}) {
    for (const char* preset : {"cartpole-softmax", "mountaincar-softmax"}) {
      auto setup = make_setup(preset, 1, beta, 91);
      Eigen::VectorXd exact_o, exact_pi;
      setup.policy->expectations(setup.s, exact_o);
      setup.policy->probabilities(setup.s, exact_pi);
      const int actions = setup.policy->num_actions();
      pqrl::Rng rng(92);
      constexpr int trials = 300, shots = 200;
      constexpr double delta = 0.05;
      // Hoeffding: each <O_a>~ is a mean of R values in [-|w_a|, |w_a|]; union bound over the
      // actions.
      const double eps_delta =
          max_weight(*setup.policy) * std::sqrt(2.0 * std::log(2.0 * actions / delta) / shots);
      int exceed = 0;
      double mean_tv = 0.0;
      for (int t = 0; t < trials; ++t) {
        // Only the estimates from the unshifted circuit matter here.
        const ShotEstimate e = setup.policy->estimate_with_shots(setup.s, 0, shots, rng);
        const double eps = (e.expectations - exact_o).cwiseAbs().maxCoeff();
        const double tv = (e.probabilities - exact_pi).cwiseAbs().sum();
        EXPECT_LE(tv, 2 * std::sinh(2 * beta * eps) + 1e-14) << preset << " beta " << beta;
        EXPECT_NEAR(e.probabilities.sum(), 1.0, 1e-13);
        if (tv > 2 * std::sinh(2 * beta * eps_delta)) ++exceed;
        mean_tv += tv / trials;
      }
      EXPECT_LE(exceed, delta * trials + 3 * std::sqrt(delta * trials)) << preset;
      EXPECT_GT(mean_tv, 0.0);
    }
  }
}

TEST(Lemma2, TotalVariationShrinksAtOneOverSqrtR) {
  auto setup = make_setup("mountaincar-softmax", 4, 1.5, 93);
  Eigen::VectorXd exact_pi;
  setup.policy->probabilities(setup.s, exact_pi);
  pqrl::Rng rng(94);
  const auto mean_tv = [&](int shots) {
    double sum = 0.0;
    constexpr int trials = 60;
    for (int t = 0; t < trials; ++t) {
      sum += (setup.policy->estimate_with_shots(setup.s, 0, shots, rng).probabilities - exact_pi)
                 .cwiseAbs()
                 .sum();
    }
    return sum / trials;
  };
  const double coarse = mean_tv(100), fine = mean_tv(1600);
  // 16x the shots: 4x smaller, within the spread of 60 trials.
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.3);
}

TEST(Lemma3, ShotGradientConvergesToTheExactGradient) {
  for (const char* preset : {"cartpole-softmax", "cartpole-raw"}) {
    auto setup = make_setup(preset, 1, 1.0, 95);
    Eigen::VectorXd exact;
    const double exact_log = setup.policy->grad_log_prob(setup.s, 1, exact);
    pqrl::Rng rng(96);
    const auto rms_error = [&](int shots) {
      double sum = 0.0;
      constexpr int trials = 20;
      for (int t = 0; t < trials; ++t) {
        const ShotEstimate e = setup.policy->estimate_with_shots(setup.s, 1, shots, rng);
        EXPECT_EQ(e.grad_log_prob.size(), exact.size());
        sum += (e.grad_log_prob - exact).squaredNorm() / static_cast<double>(exact.size());
        EXPECT_NEAR(e.log_prob, exact_log, 0.5) << preset;
      }
      return std::sqrt(sum / trials);
    };
    const double coarse = rms_error(250), fine = rms_error(4000);
    EXPECT_GT(coarse / fine, 2.5) << preset;
    EXPECT_LT(coarse / fine, 6.0) << preset;
    EXPECT_LT(fine, 0.1) << preset;
  }
}

TEST(Shots, SameSeedSameEstimateAndZeroCountIsADomainError) {
  auto setup = make_setup("cartpole-raw", 1, 1.0, 97);
  pqrl::Rng a(3), b(3);
  const auto e1 = setup.policy->estimate_with_shots(setup.s, 0, 50, a);
  const auto e2 = setup.policy->estimate_with_shots(setup.s, 0, 50, b);
  EXPECT_EQ(e1.grad_log_prob, e2.grad_log_prob);
  EXPECT_EQ(e1.probabilities, e2.probabilities);
  PqcModel m;
  m.qubits = 1;
  m.depth = 1;
  m.kind = PolicyKind::raw;
  m.projectors = {{0, 1}, {}};
  pqrl::Rng init(1);
  auto policy = make_pqc_policy(m, initial_parameters(m, init));
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(1, 0.2);
  try {
    policy->estimate_with_shots(s, 1, 10, a);
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("estimated pi(1|s) = 0 from 10 shots"));
  }
  EXPECT_THROW(setup.policy->estimate_with_shots(setup.s, 0, 0, a), std::invalid_argument);
}

}  // namespace
