// The estimation path REINFORCE trains on with shots or noise (PqcPolicy::
// estimated_probabilities / estimated_grad_log_prob): exact parameter shift against the
// adjoint pass, the shot gradient's mean against the adjoint gradient, and the
// trajectory estimates under noise against the density matrix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/quantum/density_matrix.hpp"

namespace {

using namespace pqrl::learners::policies;
using ::testing::HasSubstr;

struct Setup {
  std::unique_ptr<PqcPolicy> policy;
  Eigen::VectorXd s;
};

Setup make_setup(const char* preset, int depth, std::uint64_t seed) {
  PqcModel m = preset_model(preset, depth);
  pqrl::Rng rng(seed);
  Eigen::VectorXd p = initial_parameters(m, rng);
  const PqcLayout l = layout_of(m);
  // Weights and λ away from their initial 1, so every chain factor is exercised.
  for (Eigen::Index k = l.lambda_offset; k < l.lambda_offset + l.lambda_size; ++k)
    p[k] = pqrl::uniform(rng, 0.5, 1.5);
  for (Eigen::Index k = l.w_offset; k < l.total; ++k) p[k] = pqrl::uniform(rng, 0.5, 1.5);
  Eigen::VectorXd s(m.qubits);
  for (auto& v : s) v = pqrl::uniform(rng, -1.2, 1.2);
  return {make_pqc_policy(m, p), s};
}

TEST(ShotTraining, ExactParameterShiftMatchesTheAdjointGradient) {
  for (const char* preset : {"cartpole-softmax", "cartpole-raw", "acrobot-softmax"}) {
    auto setup = make_setup(preset, 2, 11);
    PqcPolicy& policy = *setup.policy;
    pqrl::Rng rng(1);  // never drawn from: exact, noiseless
    for (int a = 0; a < policy.num_actions(); ++a) {
      Eigen::VectorXd exact_pi, pi, adjoint, shifted;
      policy.probabilities(setup.s, exact_pi);
      const double log_adjoint = policy.grad_log_prob(setup.s, a, adjoint);
      policy.estimated_probabilities(setup.s, rng, pi);
      const double log_shifted = policy.estimated_grad_log_prob(setup.s, a, rng, shifted);
      EXPECT_LT((pi - exact_pi).cwiseAbs().maxCoeff(), 1e-12) << preset;
      EXPECT_NEAR(log_shifted, log_adjoint, 1e-12) << preset;
      ASSERT_EQ(shifted.size(), adjoint.size());
      EXPECT_LT((shifted - adjoint).cwiseAbs().maxCoeff(), 1e-10) << preset << " action " << a;
    }
  }
}

// With R shots per circuit every entry of ∇log π~ is a smooth function of independent
// means, so its mean over N repetitions is the exact gradient up to a bias of order 1/R
// (π~ enters nonlinearly) and a standard error σ/√N. Here σ is the sample standard
// deviation of the N estimates; the next test checks, where the variance is known in
// closed form, that the shot noise has exactly that variance.
TEST(ShotTraining, ShotGradientMeanMatchesTheAdjointGradient) {
  auto setup = make_setup("cartpole-softmax", 1, 21);
  PqcPolicy& policy = *setup.policy;
  Eigen::VectorXd pi, adjoint;
  policy.probabilities(setup.s, pi);
  policy.grad_log_prob(setup.s, 0, adjoint);
  EstimationOptions options;
  options.shots = 2000;
  policy.set_estimation(options);
  pqrl::Rng rng(5);
  constexpr int repetitions = 200;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(adjoint.size());
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(adjoint.size());
  Eigen::VectorXd g;
  for (int r = 0; r < repetitions; ++r) {
    policy.estimated_probabilities(setup.s, rng, pi);
    policy.estimated_grad_log_prob(setup.s, 0, rng, g);
    sum += g;
    sum_sq += g.cwiseProduct(g);
  }
  const Eigen::VectorXd mean = sum / repetitions;
  const Eigen::VectorXd var =
      (sum_sq / repetitions - mean.cwiseProduct(mean)) * repetitions / (repetitions - 1.0);
  int checked = 0;
  for (Eigen::Index k = 0; k < adjoint.size(); ++k) {
    const double se = std::sqrt(var[k] / repetitions);
    // The shot noise of one estimate is of order 1/√R, so se ≈ 1/√(R·N) ≈ 1.6e-3 here.
    EXPECT_LT(se, 0.01) << k;
    EXPECT_LT(std::abs(mean[k] - adjoint[k]), 4.5 * se + 1e-9) << "entry " << k;
    ++checked;
  }
  EXPECT_EQ(checked, policy.num_parameters());
}

// One qubit, RAW-PQC with P_0 = |0><0|: after H, Ry(φ0), Rz(φ1), Ry(λ0·s), Rz(λ1·s),
// Ry(φ2), Rz(φ3), π(0) = <P_0> is a known function, and every estimate is a binomial
// mean, so the variance of the shot estimate of ∂π(0)/∂p_k is known exactly:
// (c/2)²(p₊(1−p₊) + p₋(1−p₋))/R with p± the exact π(0) of the two shifted circuits.
// The shifted circuits are independent of the unshifted one, so the Jacobian row is
// unbiased: checked here through ∇log π~(0)·π~(0) = ∇π~(0), which undoes the division.
TEST(ShotTraining, ShotJacobianHasTheKnownBinomialVariance) {
  PqcModel m;
  m.qubits = 1;
  m.depth = 1;
  m.kind = PolicyKind::raw;
  m.projectors = {{0}, {1}};
  const PqcLayout l = layout_of(m);
  Eigen::VectorXd p(l.total);
  p << 0.3, -0.7, 1.1, 0.4, 0.8, 1.3;  // φ0..φ3, λ0, λ1 (layout: phi then lambda)
  ASSERT_EQ(l.total, 6);
  auto policy = make_pqc_policy(m, p);
  Eigen::VectorXd s(1);
  s << 0.9;
  // Exact shifted probabilities through independent rebinding: shifting an angle by
  // ±π/2 is p_k ± π/2 for φ and λ_k ± π/(2s) for the encoding gates.
  const auto pi0 = [&](const Eigen::VectorXd& q) {
    auto other = make_pqc_policy(m, q);
    Eigen::VectorXd pr;
    other->probabilities(s, pr);
    return pr[0];
  };
  constexpr int shots = 500, repetitions = 1000;
  EstimationOptions options;
  options.shots = shots;
  policy->set_estimation(options);
  Eigen::VectorXd exact_grad;
  policy->grad_log_prob(s, 0, exact_grad);
  Eigen::VectorXd exact_pi;
  policy->probabilities(s, exact_pi);
  pqrl::Rng rng(17);
  for (Eigen::Index k = 0; k < l.total; ++k) {
    const bool encoding = k >= l.lambda_offset;
    const double step = encoding ? std::numbers::pi / (2 * s[0]) : std::numbers::pi / 2;
    const double c = encoding ? s[0] : 1.0;
    Eigen::VectorXd plus = p, minus = p;
    plus[k] += step;
    minus[k] -= step;
    const double pp = pi0(plus), pm = pi0(minus);
    EXPECT_NEAR(c * (pp - pm) / 2, exact_grad[k] * exact_pi[0], 1e-12) << k;
    const double sd = std::abs(c) / 2 * std::sqrt((pp * (1 - pp) + pm * (1 - pm)) / shots);
    double sum = 0.0, sum_sq = 0.0;
    pqrl::Rng r(100 + static_cast<std::uint64_t>(k));
    for (int t = 0; t < repetitions; ++t) {
      Eigen::VectorXd pi, g;
      policy->estimated_probabilities(s, r, pi);
      if (!(pi[0] > 0.0)) continue;
      policy->estimated_grad_log_prob(s, 0, r, g);
      const double d = g[k] * pi[0];  // the shot estimate of ∂π(0)/∂p_k
      sum += d;
      sum_sq += d * d;
    }
    const double mean = sum / repetitions;
    const double var = sum_sq / repetitions - mean * mean;
    EXPECT_LT(std::abs(mean - c * (pp - pm) / 2), 4.5 * sd / std::sqrt(repetitions)) << k;
    // The sample variance against the known one (relative sd of a variance ≈ √(2/N)).
    EXPECT_NEAR(var / (sd * sd), 1.0, 4.5 * std::sqrt(2.0 / repetitions)) << k;
  }
}

TEST(ShotTraining, EstimatesAreSeededAndClonesKeepTheOptions) {
  auto setup = make_setup("cartpole-softmax", 1, 31);
  EstimationOptions options;
  options.shots = 64;
  setup.policy->set_estimation(options);
  auto clone = setup.policy->clone();
  auto& copy = dynamic_cast<PqcPolicy&>(*clone);
  EXPECT_EQ(copy.estimation(), options);
  pqrl::Rng a(9), b(9);
  Eigen::VectorXd pa, pb, ga, gb;
  setup.policy->estimated_probabilities(setup.s, a, pa);
  copy.estimated_probabilities(setup.s, b, pb);
  setup.policy->estimated_grad_log_prob(setup.s, 1, a, ga);
  copy.estimated_grad_log_prob(setup.s, 1, b, gb);
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(ga, gb);
  // The gradient belongs to the π~ just estimated: another input is refused.
  Eigen::VectorXd other = setup.s;
  other[0] += 0.1;
  EXPECT_THROW(copy.estimated_grad_log_prob(other, 0, b, gb), std::logic_error);
  options.shots = -1;
  try {
    setup.policy->set_estimation(options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("shots -1 must be >= 0"));
  }
  options.shots = 0;
  options.noise.depolarizing1 = 1.5;
  EXPECT_THROW(setup.policy->set_estimation(options), std::invalid_argument);
}

// Under noise the policy's expectations are trajectory means; their mean is the exact
// noisy expectation of the density matrix, and the noisy parameter-shift derivative
// (the channels do not depend on the angles) is the density matrix's, through
// rebinding the parameters (independent of the shifted-op code).
TEST(NoisyTraining, TrajectoryEstimatesMatchTheDensityMatrix) {
  PqcModel m = preset_model("cartpole-raw", 1);
  pqrl::Rng init(41);
  const Eigen::VectorXd p = initial_parameters(m, init);
  const PqcLayout l = layout_of(m);
  auto policy = make_pqc_policy(m, p);
  Eigen::VectorXd s(m.qubits);
  s << 0.4, -0.8, 0.3, 0.9;
  pqrl::quantum::NoiseModel noise =
      pqrl::quantum::NoiseModel::parse("depolarizing:0.05,readout:0.02");
  const auto dm_pi0 = [&](const Eigen::VectorXd& q) {
    pqrl::quantum::DensityMatrixSimulator dm(build_circuit(m), noise);
    dm.bind_parameters(std::span<const double>(q.data(), static_cast<std::size_t>(l.circuit_size)));
    dm.bind_input(std::span<const double>(s.data(), static_cast<std::size_t>(s.size())));
    dm.run();
    return dm.expectation(pqrl::quantum::DiagonalObservable::projector(m.qubits, m.projectors[0]));
  };
  const double exact = dm_pi0(p);
  // ∂π(0)/∂φ_0 and ∂π(0)/∂λ_0 under noise, by shifting the parameters.
  const Eigen::Index kphi = l.phi_offset, klambda = l.lambda_offset;
  Eigen::VectorXd q = p;
  q[kphi] = p[kphi] + std::numbers::pi / 2;
  const double phi_plus = dm_pi0(q);
  q[kphi] = p[kphi] - std::numbers::pi / 2;
  const double phi_minus = dm_pi0(q);
  q = p;
  const double sq = s[0];  // λ_0 encodes s_0 (qubit 0, Ry)
  q[klambda] = p[klambda] + std::numbers::pi / (2 * sq);
  const double lambda_plus = dm_pi0(q);
  q[klambda] = p[klambda] - std::numbers::pi / (2 * sq);
  const double lambda_minus = dm_pi0(q);
  const double d_phi = (phi_plus - phi_minus) / 2, d_lambda = sq * (lambda_plus - lambda_minus) / 2;

  EstimationOptions options;
  options.noise = noise;
  options.trajectories = 20;
  policy->set_estimation(options);
  constexpr int repetitions = 300;
  double sum_p = 0, sum_p2 = 0, sum_dphi = 0, sum_dphi2 = 0, sum_dl = 0, sum_dl2 = 0;
  pqrl::Rng rng(43);
  for (int r = 0; r < repetitions; ++r) {
    Eigen::VectorXd pi, g;
    policy->estimated_probabilities(s, rng, pi);
    policy->estimated_grad_log_prob(s, 0, rng, g);
    sum_p += pi[0];
    sum_p2 += pi[0] * pi[0];
    const double a = g[kphi] * pi[0], b = g[klambda] * pi[0];
    sum_dphi += a;
    sum_dphi2 += a * a;
    sum_dl += b;
    sum_dl2 += b * b;
  }
  const auto check = [&](double sum, double sum2, double truth, const char* what) {
    const double mean = sum / repetitions;
    const double se = std::sqrt(std::max(sum2 / repetitions - mean * mean, 0.0) / repetitions);
    EXPECT_LT(std::abs(mean - truth), 4.5 * se + 1e-12) << what << " mean " << mean;
    EXPECT_GT(se, 0.0) << what;  // the trajectories do fluctuate
  };
  check(sum_p, sum_p2, exact, "pi(0)");
  check(sum_dphi, sum_dphi2, d_phi, "d pi(0) / d phi_0");
  check(sum_dl, sum_dl2, d_lambda, "d pi(0) / d lambda_0");
  // And the noise is visible: the noiseless π(0) is many standard errors away.
  Eigen::VectorXd clean;
  make_pqc_policy(m, p)->probabilities(s, clean);
  EXPECT_GT(std::abs(clean[0] - exact), 1e-3);
}

}  // namespace
