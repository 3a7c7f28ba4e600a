// evaluate_policy against the closed form on a bandit: the mean return of a fixed
// policy is horizon · Σ_a π(a|s) m_a, with the policy seeing s / observation_scale; the
// interval is 1.96 σ/√K of the returns; same seed, same returns.
#include "pqrl/learners/rl/evaluation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/core/random.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "tests/learners/rl/test_envs.hpp"

namespace {

using pqrl::Rng;
using pqrl::learners::policies::Activation;
using pqrl::learners::policies::DnnConfig;
using pqrl::learners::policies::DnnPolicy;
using pqrl::learners::rl::evaluate_policy;
using pqrl::testing::RepeatedBandit;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

DnnPolicy three_arm_policy() {
  Rng rng(5);
  DnnPolicy policy(DnnConfig{1, {}, 3, Activation::relu, 1.0}, rng);
  Eigen::VectorXd w(policy.num_parameters());
  w.setLinSpaced(-0.8, 0.9);  // π(·|s) depends on s: the scale matters
  policy.set_parameters(w);
  return policy;
}

// Mean and standard deviation of one episode's return: `horizon` independent pulls of an
// arm drawn from π(·|s), arm a paying exactly m_a.
std::pair<double, double> closed_form(DnnPolicy policy, double s, const std::vector<double>& m,
                                      int horizon) {
  Eigen::VectorXd pi;
  policy.probabilities(Eigen::VectorXd::Constant(1, s), pi);
  double mean = 0.0, square = 0.0;
  for (int a = 0; a < 3; ++a) {
    mean += pi[a] * m[static_cast<std::size_t>(a)];
    square += pi[a] * m[static_cast<std::size_t>(a)] * m[static_cast<std::size_t>(a)];
  }
  return {horizon * mean, std::sqrt(horizon * (square - mean * mean))};
}

TEST(EvaluatePolicy, MeanReturnMatchesTheClosedFormWithAndWithoutObservationScaling) {
  const std::vector<double> m = {0.1, 0.5, 1.0};
  const RepeatedBandit env(m, 5, false);
  const DnnPolicy policy = three_arm_policy();
  const long episodes = 4000;
  // The bandit's observation is always 1: unscaled the policy sees 1, scaled by 0.25 it
  // sees 4, and the two closed forms differ by far more than the tolerance.
  for (double scale : {1.0, 0.25}) {
    const Eigen::VectorXd divisor =
        scale == 1.0 ? Eigen::VectorXd() : Eigen::VectorXd::Constant(1, scale);
    const auto result = evaluate_policy(env, policy, divisor, episodes, 11, 1000);
    const auto [mean, sd] = closed_form(policy, 1.0 / scale, m, 5);
    const double se = sd / std::sqrt(static_cast<double>(episodes));
    EXPECT_NEAR(result.mean, mean, 4.5 * se) << "scale " << scale;
    EXPECT_NEAR(result.stddev, sd, 0.1 * sd);
    EXPECT_NEAR(result.half_width, 1.96 * result.stddev / std::sqrt(4000.0), 1e-12);
    ASSERT_EQ(result.returns.size(), 4000u);
    double sum = 0.0;
    for (double r : result.returns) sum += r;
    EXPECT_NEAR(result.mean, sum / 4000.0, 1e-12);
    EXPECT_EQ(result.truncated_by_cap, 0);
  }
  const auto [unscaled, sd1] = closed_form(policy, 1.0, m, 5);
  const auto [scaled, sd4] = closed_form(policy, 4.0, m, 5);
  EXPECT_GT(std::abs(unscaled - scaled), 20 * (sd1 + sd4) / std::sqrt(4000.0));
}

TEST(EvaluatePolicy, SameSeedSameReturnsAndBadSettingsAreRefused) {
  const RepeatedBandit env({0.2, 0.6, 0.9}, 3, true);
  const DnnPolicy policy = three_arm_policy();
  const auto a = evaluate_policy(env, policy, {}, 50, 3, 1000);
  const auto b = evaluate_policy(env, policy, {}, 50, 3, 1000);
  const auto c = evaluate_policy(env, policy, {}, 50, 4, 1000);
  EXPECT_EQ(a.returns, b.returns);
  EXPECT_NE(a.returns, c.returns);
  // Episodes cut at the step cap are counted.
  EXPECT_EQ(evaluate_policy(env, policy, {}, 7, 3, 2).truncated_by_cap, 7);
  EXPECT_THAT([&] { evaluate_policy(env, policy, {}, 0, 3, 10); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("episodes 0 outside")));
  EXPECT_THAT([&] { evaluate_policy(env, policy, Eigen::VectorXd::Ones(2), 5, 3, 10); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale has 2 entries")));
}

}  // namespace
