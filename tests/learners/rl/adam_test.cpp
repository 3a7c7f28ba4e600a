#include "pqrl/learners/rl/adam.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using pqrl::learners::ParameterGroup;
using pqrl::learners::rl::Adam;
using pqrl::learners::rl::AdamConfig;
using ::testing::HasSubstr;

TEST(Adam, TwoStepsMatchTheHandComputation) {
  // One parameter, lr 0.1, g1 = 2, g2 = -1, Keras constants.
  Adam adam(Eigen::VectorXd::Constant(1, 0.1));
  Eigen::VectorXd p = Eigen::VectorXd::Constant(1, 1.0);
  adam.descend(p, Eigen::VectorXd::Constant(1, 2.0));
  // m = 0.2, v = 0.004; m̂ = 2, v̂ = 4: step 0.1 · 2 / (2 + 1e-7).
  EXPECT_DOUBLE_EQ(p[0], 1.0 - 0.1 * 2.0 / (2.0 + 1e-7));
  const double after_one = p[0];
  adam.descend(p, Eigen::VectorXd::Constant(1, -1.0));
  const double m = 0.9 * 0.2 + 0.1 * -1.0;       // 0.08
  const double v = 0.999 * 0.004 + 0.001 * 1.0;  // 0.004996
  const double mhat = m / (1 - 0.81);
  const double vhat = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(p[0], after_one - 0.1 * mhat / (std::sqrt(vhat) + 1e-7), 1e-15);
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, AscendClimbsAndPerParameterRatesScaleTheStep) {
  Eigen::VectorXd rates(2);
  rates << 0.1, 0.01;
  Adam adam(rates);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(2);
  adam.ascend(p, Eigen::VectorXd::Constant(2, 3.0));
  // The first step of Adam moves by about the learning rate, in the gradient's direction.
  EXPECT_NEAR(p[0], 0.1, 1e-7);
  EXPECT_NEAR(p[1], 0.01, 1e-8);
}

TEST(Adam, AmsgradKeepsTheLargestSecondMoment) {
  AdamConfig config;
  config.amsgrad = true;
  Adam ams(Eigen::VectorXd::Constant(1, 0.1), config);
  Adam plain(Eigen::VectorXd::Constant(1, 0.1));
  Eigen::VectorXd pa = Eigen::VectorXd::Zero(1), pp = Eigen::VectorXd::Zero(1);
  for (double g : {10.0, 0.1, 0.1}) {
    ams.descend(pa, Eigen::VectorXd::Constant(1, g));
    plain.descend(pp, Eigen::VectorXd::Constant(1, g));
  }
  // v after step 1 is 0.001·100 = 0.1 and only decays afterwards; v_max keeps it.
  const double v_max = ams.state_json().at("v_max")[0].get<double>();
  const double v = ams.state_json().at("v")[0].get<double>();
  EXPECT_NEAR(v_max, 0.001 * 100.0, 1e-15);
  EXPECT_LT(v, v_max);
  EXPECT_NE(pa[0], pp[0]);
}

TEST(Adam, StateRoundTripsExactly) {
  Adam a(Eigen::VectorXd::Constant(3, 0.05));
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd g(3);
  g << 0.3, -1.0 / 3.0, 1e-9;
  a.descend(p, g);
  a.descend(p, g);
  Adam b(Eigen::VectorXd::Constant(3, 0.05));
  b.restore_state(nlohmann::json::parse(a.state_json().dump()));
  Eigen::VectorXd pa = p, pb = p;
  a.descend(pa, g);
  b.descend(pb, g);
  EXPECT_EQ(pa, pb);
  EXPECT_THROW(Adam(Eigen::VectorXd::Constant(2, 0.05)).restore_state(a.state_json()),
               std::invalid_argument);
}

TEST(Adam, LearningRatesForGroups) {
  const std::vector<ParameterGroup> groups = {{"phi", 0, 3}, {"lambda", 3, 2}, {"w", 5, 1}};
  const Eigen::VectorXd r =
      pqrl::learners::rl::learning_rates_for(groups, 6, {{"lambda", 0.1}, {"w", 0.2}}, 0.01);
  Eigen::VectorXd expected(6);
  expected << 0.01, 0.01, 0.01, 0.1, 0.1, 0.2;
  EXPECT_EQ(r, expected);
  try {
    pqrl::learners::rl::learning_rates_for(groups, 6, {{"theta", 0.1}}, 0.01);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no parameter group 'theta' (groups: phi, lambda, w)"));
  }
  EXPECT_THROW(pqrl::learners::rl::learning_rates_for(groups, 6, {{"w", -1.0}}, 0.01),
               std::invalid_argument);
}

TEST(Adam, RejectsBadConstantsAndSizes) {
  AdamConfig bad;
  bad.beta1 = 1.0;
  EXPECT_THROW(Adam(Eigen::VectorXd::Zero(1), bad), std::invalid_argument);
  Adam adam(Eigen::VectorXd::Zero(2));
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3);
  try {
    adam.descend(p, Eigen::VectorXd::Zero(3));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("Adam: 3 parameters and 3 gradient entries, expected 2"));
  }
}

}  // namespace
