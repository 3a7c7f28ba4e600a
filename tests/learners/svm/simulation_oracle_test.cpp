#include "pqrl/learners/svm/simulation_oracle.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

// A classical agent holding a DlpEnv& cannot read the record: recorded_log is
// protected, so this expression does not compile outside SimulationOracleAccess.
template <class Env>
concept CanReadRecordDirectly = requires(const Env& env, const BigInt& x) {
  env.recorded_log(x);
};
static_assert(!CanReadRecordDirectly<pqrl::envs::DlpEnv>);
static_assert(!CanReadRecordDirectly<pqrl::envs::SlDlp>);

TEST(SimulationOracle, ReadsTheEnvironmentsRecord) {
  const pqrl::dlp::Group group{BigInt(1019)};
  const BigInt g = group.smallest_generator();
  pqrl::envs::SlDlp env(group, g, BigInt(10), {4, 1.0});
  svm::SimulationOracle oracle(group, g);
  oracle.attach_environment(env);
  auto obs = env.reset(3);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(oracle.log(obs.x), pqrl::dlp::dlog(group, g, obs.x));
    obs = env.step(0).observation;
  }
  // A state the environment never emitted is unknown without the solver.
  BigInt unseen(1);
  while (pqrl::envs::SimulationOracleAccess::recorded_log(env, unseen)) unseen += 1;
  EXPECT_FALSE(oracle.try_log(unseen).has_value());
  try {
    oracle.log(unseen);
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("log_g(" + pqrl::dlp::to_string(unseen) + ")"));
  }
  oracle.enable_solver(1 << 20);
  EXPECT_EQ(oracle.log(unseen), pqrl::dlp::dlog(group, g, unseen));
}

TEST(SimulationOracle, RemembersSamplesAndRejectsForeignEnvironments) {
  const pqrl::dlp::Group group{BigInt(467)};
  const BigInt g = group.smallest_generator();
  const pqrl::dlp::Concept target(group, g, BigInt(5));
  svm::SimulationOracle oracle(group, g);
  pqrl::Rng rng(1);
  const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
  oracle.remember(sample);
  EXPECT_EQ(oracle.log(sample.point.x), sample.log.y);
  const pqrl::dlp::Group other{BigInt(503)};
  pqrl::envs::SlDlp foreign(other, other.smallest_generator(), BigInt(1));
  EXPECT_THROW(oracle.attach_environment(foreign), std::invalid_argument);
  EXPECT_THROW(svm::SimulationOracle(group, BigInt(1)), std::domain_error);
}

}  // namespace
