// Finite shots: outcome frequencies against |ψ|² (Pearson χ²), the 1/√R rate of
// expectation estimates (the sum of squared standardised errors over K runs is
// about χ²_K), and unbiased shot-based parameter-shift gradients with the
// variance the two-term rule predicts. Fixed seeds; tolerances from R and K.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/quantum/parameter_shift.hpp"
#include "pqrl/quantum/shots.hpp"
#include "tests/quantum/dense_oracle.hpp"

namespace {

using namespace pqrl::quantum;

Circuit small_circuit() {
  Circuit c(3, 0, 3);
  for (int q = 0; q < 3; ++q) c.h(q);
  c.ry(0, Angle::trainable(0));
  c.rzz(0, 1, Angle::trainable(1));
  c.rx(1, Angle::scaled_input(2, 0));
  c.cnot(1, 2);
  c.ry(2, Angle::trainable(0));
  c.rx(0, Angle::trainable(1));
  return c;
}

Simulator bound_simulator() {
  Simulator sim(small_circuit());
  sim.bind_parameters(std::vector<double>{0.7, -1.1, 0.9});
  sim.bind_input(std::vector<double>{0.6, 0.0, 0.0});
  sim.run();
  return sim;
}

TEST(Shots, OutcomeFrequenciesPassAPearsonChiSquareTest) {
  const Simulator sim = bound_simulator();
  ShotSampler sampler(3);
  pqrl::Rng rng(51);
  std::vector<std::uint64_t> outcomes;
  constexpr int shots = 40000;
  sampler.sample(sim.state(), shots, rng, outcomes);
  std::vector<double> counts(8, 0.0);
  for (const auto o : outcomes) counts[o] += 1.0;
  double chi2 = 0.0;
  for (std::uint64_t i = 0; i < 8; ++i) {
    const double expected = shots * sim.state().probability(i);
    ASSERT_GT(expected, 50.0);
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  // 7 degrees of freedom: P(χ² > 24.32) = 0.001.
  EXPECT_LT(chi2, 24.32);
  // A wrong distribution (uniform) is rejected by the same statistic.
  double chi2_uniform = 0.0;
  for (std::uint64_t i = 0; i < 8; ++i)
    chi2_uniform += (counts[i] - shots / 8.0) * (counts[i] - shots / 8.0) / (shots / 8.0);
  EXPECT_GT(chi2_uniform, 24.32);
}

TEST(Shots, SameSeedSameOutcomes) {
  const Simulator sim = bound_simulator();
  ShotSampler sampler(3);
  std::vector<std::uint64_t> a, b;
  pqrl::Rng r1(5), r2(5);
  sampler.sample(sim.state(), 500, r1, a);
  sampler.sample(sim.state(), 500, r2, b);
  EXPECT_EQ(a, b);
}

TEST(Shots, EstimatesConvergeAtOneOverSqrtR) {
  const Simulator sim = bound_simulator();
  const std::vector<ZTerm> terms{{1.0, {0, 2}}};
  const auto z = DiagonalObservable::z_sum(3, terms);
  const double truth = z.expectation(sim.state());
  const double variance = 1.0 - truth * truth;  // Var of a ±1 outcome
  ASSERT_GT(variance, 0.1);
  ShotSampler sampler(3);
  pqrl::Rng rng(52);
  std::vector<std::uint64_t> outcomes;
  constexpr int repeats = 200;
  std::vector<double> log_r, log_rmse;
  for (const int shots : {100, 400, 1600, 6400}) {
    double sum_sq = 0.0;
    for (int k = 0; k < repeats; ++k) {
      sampler.sample(sim.state(), shots, rng, outcomes);
      const double err = estimate_diagonal(outcomes, z.span()) - truth;
      sum_sq += err * err;
    }
    // Σ_k (err_k / σ_R)² ≈ χ²_K: mean K, sd √(2K); 5 sd either side.
    const double statistic = sum_sq / (variance / shots);
    EXPECT_GT(statistic, repeats - 5 * std::sqrt(2.0 * repeats)) << shots << " shots";
    EXPECT_LT(statistic, repeats + 5 * std::sqrt(2.0 * repeats)) << shots << " shots";
    log_r.push_back(std::log(shots));
    log_rmse.push_back(0.5 * std::log(sum_sq / repeats));
  }
  // Least-squares slope of log RMSE against log R: -1/2.
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < log_r.size(); ++i) mx += log_r[i] / 4, my += log_rmse[i] / 4;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < log_r.size(); ++i)
    sxy += (log_r[i] - mx) * (log_rmse[i] - my), sxx += (log_r[i] - mx) * (log_r[i] - mx);
  EXPECT_NEAR(sxy / sxx, -0.5, 0.1);
}

TEST(Shots, ShotParameterShiftIsUnbiasedWithThePredictedVariance) {
  Simulator sim = bound_simulator();
  const std::vector<ZTerm> terms{{1.0, {1}}};
  const std::vector<DiagonalObservable> obs{DiagonalObservable::z_sum(3, terms)};
  std::vector<double> exact(3);
  parameter_shift_gradient(sim, obs[0].span(), exact);
  // Predicted variance of each component: Σ over its ops of factor²·(σ₊² + σ₋²)/(4R).
  constexpr int shots = 2000;
  std::vector<double> predicted(3, 0.0);
  const auto& ops = sim.circuit().ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (ops[k].angle.source != AngleSource::parameter &&
        ops[k].angle.source != AngleSource::scaled_input)
      continue;
    const double factor = ops[k].angle.source == AngleSource::parameter ? 1.0 : sim.input()[0];
    for (const double sign : {1.0, -1.0}) {
      sim.run_shifted(k, sign * 1.5707963267948966);
      const double m = obs[0].expectation(sim.state());
      predicted[static_cast<std::size_t>(ops[k].angle.parameter)] +=
          factor * factor * (1.0 - m * m) / (4.0 * shots);
    }
  }
  sim.run();
  ShotSampler sampler(3);
  pqrl::Rng rng(53);
  constexpr int repeats = 300;
  std::vector<double> mean(3, 0.0), sum_sq(3, 0.0);
  Eigen::MatrixXd jac;
  Eigen::VectorXd values;
  for (int r = 0; r < repeats; ++r) {
    shot_parameter_shift_jacobian(sim, sampler, obs, shots, rng, jac, values);
    for (int k = 0; k < 3; ++k) {
      mean[static_cast<std::size_t>(k)] += jac(0, k) / repeats;
      sum_sq[static_cast<std::size_t>(k)] += (jac(0, k) - exact[static_cast<std::size_t>(k)]) *
                                             (jac(0, k) - exact[static_cast<std::size_t>(k)]);
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    // Mean within 5 standard errors; Σ squared standardised errors ≈ χ²_K.
    EXPECT_NEAR(mean[k], exact[k], 5 * std::sqrt(predicted[k] / repeats)) << "parameter " << k;
    const double statistic = sum_sq[k] / predicted[k];
    EXPECT_GT(statistic, repeats - 5 * std::sqrt(2.0 * repeats)) << "parameter " << k;
    EXPECT_LT(statistic, repeats + 5 * std::sqrt(2.0 * repeats)) << "parameter " << k;
  }
}

TEST(Shots, BadArgumentsThrow) {
  const Simulator sim = bound_simulator();
  ShotSampler sampler(3);
  pqrl::Rng rng(1);
  std::vector<std::uint64_t> outcomes;
  EXPECT_THROW(sampler.sample(sim.state(), 0, rng, outcomes), std::invalid_argument);
  EXPECT_THROW(sampler.sample(StateVector(2), 10, rng, outcomes), std::invalid_argument);
  EXPECT_THROW((void)estimate_diagonal(outcomes, std::vector<double>{1.0}), std::invalid_argument);
  const std::vector<std::uint64_t> bad{9};
  EXPECT_THROW((void)estimate_diagonal(bad, std::vector<double>(8, 1.0)), std::invalid_argument);
}

}  // namespace
