#include "pqrl/envs/env.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace {

// A counter environment that never terminates on its own: the observation is the step count.
class Counter final : public pqrl::envs::Env {
 public:
  std::string id() const override { return "Counter"; }
  Eigen::VectorXd reset(std::uint64_t) override { return reset(); }
  Eigen::VectorXd reset() override {
    t_ = 0;
    return Eigen::VectorXd::Constant(1, 0.0);
  }
  pqrl::envs::StepResult step(int action) override {
    if (action < 0 || action >= 2) throw std::out_of_range("Counter: bad action");
    ++t_;
    return {Eigen::VectorXd::Constant(1, t_), 1.0, t_ == terminal_at_, false};
  }
  int num_actions() const override { return 2; }
  pqrl::envs::BoxSpace observation_space() const override {
    return {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1e9)};
  }
  std::unique_ptr<Env> clone() const override { return std::make_unique<Counter>(*this); }
  int terminal_at_ = -1;

 private:
  int t_ = 0;
};

TEST(TimeLimit, TruncatesOnTheStepThatReachesTheLimit) {
  pqrl::envs::TimeLimit env(std::make_unique<Counter>(), 3);
  env.reset(1);
  EXPECT_FALSE(env.step(0).truncated);
  EXPECT_FALSE(env.step(0).truncated);
  const auto last = env.step(0);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_EQ(env.elapsed_steps(), 3);
}

TEST(TimeLimit, SteppingAfterTheEndOrBeforeResetThrowsLogicError) {
  pqrl::envs::TimeLimit env(std::make_unique<Counter>(), 1);
  EXPECT_THROW(env.step(0), std::logic_error);
  env.reset();
  env.step(0);
  try {
    env.step(0);
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("Counter"));
  }
}

TEST(TimeLimit, TerminatedAndTruncatedCanHoldOnTheSameStep) {
  auto inner = std::make_unique<Counter>();
  inner->terminal_at_ = 2;
  pqrl::envs::TimeLimit env(std::move(inner), 2);
  env.reset();
  env.step(1);
  const auto r = env.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.truncated);
}

TEST(TimeLimit, RejectsBadConstruction) {
  EXPECT_THROW(pqrl::envs::TimeLimit(nullptr, 5), std::invalid_argument);
  EXPECT_THROW(pqrl::envs::TimeLimit(std::make_unique<Counter>(), 0), std::invalid_argument);
}

TEST(TimeLimit, CloneContinuesFromTheSameCount) {
  pqrl::envs::TimeLimit env(std::make_unique<Counter>(), 3);
  env.reset();
  env.step(0);
  auto copy = env.clone();
  env.step(0);
  copy->step(0);
  EXPECT_TRUE(env.step(0).truncated);
  EXPECT_TRUE(copy->step(0).truncated);
}

TEST(Env, StateAccessorsDefaultToLogicError) {
  Counter env;
  EXPECT_THAT([&] { (void)env.state(); },
              ::testing::ThrowsMessage<std::logic_error>(
                  ::testing::HasSubstr("Counter does not expose its state")));
  EXPECT_THAT(
      [&] { env.set_state(Eigen::VectorXd::Zero(1)); },
      ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr("Counter does not support")));
  pqrl::envs::TimeLimit limited(std::make_unique<Counter>(), 2);
  EXPECT_THROW(limited.set_state(Eigen::VectorXd::Zero(1)), std::logic_error);
  EXPECT_THROW(limited.step(0), std::logic_error);  // a failed set_state starts nothing
}

}  // namespace
