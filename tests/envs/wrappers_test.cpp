// The generic wrappers of envs/wrappers.hpp and envs/observation_transform.hpp, on a
// counter environment whose every observation is the step count, so that each
// wrapper's effect can be checked against the count by hand.
#include "pqrl/envs/wrappers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "pqrl/envs/env.hpp"
#include "pqrl/envs/observation_transform.hpp"

namespace {

using pqrl::envs::BudgetEnd;
using pqrl::envs::StepBudget;
using pqrl::envs::TimeLimit;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Observation: the number of steps taken since construction (not since reset), so a
// step that did not reach the environment shows as a repeated count.
class Ticker final : public pqrl::envs::Env {
 public:
  std::string id() const override { return "Ticker"; }
  Eigen::VectorXd reset(std::uint64_t) override { return reset(); }
  Eigen::VectorXd reset() override { return Eigen::VectorXd::Constant(1, ticks_); }
  pqrl::envs::StepResult step(int) override {
    ++ticks_;
    return {Eigen::VectorXd::Constant(1, ticks_), 1.0, ticks_ % terminal_every_ == 0, false};
  }
  int num_actions() const override { return 2; }
  pqrl::envs::BoxSpace observation_space() const override {
    return {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1e9)};
  }
  std::unique_ptr<Env> clone() const override { return std::make_unique<Ticker>(*this); }
  int terminal_every_ = 1000;
  int ticks_ = 0;
};

TEST(StepBudget, TruncatesTheStepBeyondTheBudgetAndNeverTerminates) {
  StepBudget env(std::make_unique<Ticker>(), 3);
  env.reset(1);
  for (int t = 1; t <= 3; ++t) {
    const auto r = env.step(0);
    EXPECT_EQ(r.observation[0], t);
    EXPECT_FALSE(r.done());
  }
  EXPECT_EQ(env.remaining(), 0u);
  const auto cut = env.step(0);
  EXPECT_TRUE(cut.truncated);
  EXPECT_FALSE(cut.terminated);
  EXPECT_EQ(cut.reward, 0.0);
  EXPECT_EQ(cut.observation[0], 3.0);  // the last observation again: Ticker was not stepped
  EXPECT_EQ(dynamic_cast<const Ticker&>(env.inner()).ticks_, 3);
  EXPECT_THAT([&] { env.step(0); },
              ThrowsMessage<std::logic_error>(HasSubstr("episode of Ticker has ended")));
  // A new episode is free and ends at its first step.
  EXPECT_EQ(env.reset()[0], 3.0);
  EXPECT_TRUE(env.step(0).truncated);
  EXPECT_EQ(env.steps(), 3u);
}

TEST(StepBudget, AnEpisodeEndingInsideTheBudgetKeepsItsOwnFlags) {
  auto ticker = std::make_unique<Ticker>();
  ticker->terminal_every_ = 2;
  StepBudget env(std::move(ticker), 5);
  env.reset();
  EXPECT_FALSE(env.step(0).done());
  const auto end = env.step(0);
  EXPECT_TRUE(end.terminated);
  EXPECT_FALSE(end.truncated);
}

TEST(StepBudget, RefuseModeThrowsNamingTheBudget) {
  Ticker ticker;
  StepBudget env(ticker, 1, BudgetEnd::refuse);  // borrowed
  env.reset();
  env.step(0);
  EXPECT_EQ(ticker.ticks_, 1);
  EXPECT_THAT([&] { env.step(0); }, ThrowsMessage<std::logic_error>(
                                        HasSubstr("interaction budget of 1 steps exhausted")));
}

TEST(StepBudget, CloneIsIndependentAndKeepsTheRemainingBudget) {
  Ticker ticker;
  StepBudget env(ticker, 4);
  env.reset();
  env.step(0);
  auto copy = env.clone();
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(copy->step(0).done());
  EXPECT_TRUE(copy->step(0).truncated);  // the copy had 3 steps left
  EXPECT_EQ(ticker.ticks_, 1);           // the borrowed original was not stepped
  EXPECT_EQ(env.steps(), 1u);
  EXPECT_EQ(env.step(0).observation[0], 2.0);
}

TEST(TimeLimit, CloneIsIndependent) {
  TimeLimit env(std::make_unique<Ticker>(), 5);
  env.reset();
  env.step(0);
  auto copy = env.clone();
  copy->step(0);
  copy->step(0);
  EXPECT_EQ(env.elapsed_steps(), 1);
  EXPECT_EQ(env.step(0).observation[0], 2.0);  // the original's Ticker is at 1, not 3
}

TEST(ObservationTransform, MapsObservationsAndPassesEverythingElse) {
  auto ticker = std::make_unique<Ticker>();
  ticker->terminal_every_ = 2;
  pqrl::envs::ObservationTransform<Eigen::VectorXd> env(
      std::move(ticker),
      [](const Eigen::VectorXd& v) { return Eigen::Vector2d(v[0], -v[0]).eval(); },
      {Eigen::Vector2d(0, -1e9), Eigen::Vector2d(1e9, 0)}, "mirrored");
  EXPECT_EQ(env.id(), "Ticker/mirrored");
  EXPECT_EQ(env.num_actions(), 2);
  EXPECT_EQ(env.observation_space().dim(), 2);
  EXPECT_EQ(env.reset(3), Eigen::Vector2d(0, 0));
  const auto first = env.step(1);
  EXPECT_EQ(first.observation, Eigen::Vector2d(1, -1));
  EXPECT_EQ(first.reward, 1.0);
  EXPECT_FALSE(first.done());
  auto copy = env.clone();
  const auto second = env.step(1);
  EXPECT_TRUE(second.terminated);
  EXPECT_EQ(copy->step(1).observation, Eigen::Vector2d(2, -2));  // its own Ticker, also at 1
  EXPECT_THROW(pqrl::envs::ObservationTransform<Eigen::VectorXd>(nullptr, {}, {}, "x"),
               std::invalid_argument);
}

}  // namespace
