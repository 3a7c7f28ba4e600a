// REINFORCE on the parameter-shift path: policies and gradients from R shots (Lemmas
// 2–3) or under noise, seeded per episode, with the shot budget reported.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_spec.hpp"

namespace {

using namespace pqrl::learners::rl;
using ::testing::HasSubstr;

RunRequest small_request() {
  RunRequest r;
  r.env = "CartPole-v1";
  r.model = "softmax";
  r.depth = 1;
  r.episodes = 6;
  r.batch_size = 3;
  r.seed = 2;
  return r;
}

struct Trained {
  std::vector<EpisodeRecord> curve;
  Eigen::VectorXd parameters;
  long long shots_used = 0;
  long circuits_per_step = 0;
};

Trained train(const RunSpec& spec, int threads) {
  auto env = make_env(spec);
  auto policy = make_policy(spec, *env);
  TrainerConfig config = spec.trainer;
  config.threads = threads;
  ReinforceTrainer trainer(*env, *policy, config);
  trainer.run();
  return {trainer.curve(), trainer.policy().parameters(), trainer.shots_used(),
          trainer.circuits_per_step()};
}

void expect_same_run(const Trained& a, const Trained& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].episode_return, b.curve[i].episode_return) << i;
    EXPECT_EQ(a.curve[i].length, b.curve[i].length) << i;
  }
  EXPECT_EQ(a.parameters, b.parameters);  // bit for bit
}

TEST(ShotTraining, SameSeedSameRunForAnyThreadCount) {
  RunRequest r = small_request();
  r.shots = 40;
  const RunSpec spec = paper_run_spec(r);
  EXPECT_EQ(spec.trainer.gradient, GradientMethod::parameter_shift);  // implied by the shots
  const Trained one = train(spec, 1);
  expect_same_run(one, train(spec, 2));
  expect_same_run(one, train(spec, 3));
  r.seed = 3;
  EXPECT_NE(one.parameters, train(paper_run_spec(r), 1).parameters);
}

TEST(ShotTraining, ShotBudgetIsShotsTimesCircuitsPerStep) {
  RunRequest r = small_request();
  r.shots = 25;
  const RunSpec spec = paper_run_spec(r);
  const Trained t = train(spec, 1);
  // Every op of the ansatz reads its own parameter (φ, θ, λ): 2 shifted circuits per
  // circuit parameter, plus the unshifted one.
  const auto layout = pqrl::learners::policies::layout_of(spec.model.pqc);
  EXPECT_EQ(t.circuits_per_step, 1 + 2 * layout.circuit_size);
  long long steps = 0;
  for (const auto& e : t.curve) steps += e.length;
  EXPECT_EQ(t.shots_used, steps * 25 * t.circuits_per_step);
  const std::string csv = curve_csv(t.curve, 25LL * t.circuits_per_step);
  EXPECT_THAT(csv, HasSubstr("wall_seconds,shots\n"));
  EXPECT_THAT(
      csv, HasSubstr("," + std::to_string(t.curve[0].length * 25LL * t.circuits_per_step) + "\n"));
  EXPECT_THAT(curve_csv(t.curve), Not(HasSubstr("shots")));
}

TEST(ShotTraining, ExactParameterShiftGivesTheAdjointBatchGradient) {
  RunRequest r = small_request();
  const RunSpec adjoint_spec = paper_run_spec(r);
  r.gradient = GradientMethod::parameter_shift;
  const RunSpec shift_spec = paper_run_spec(r);
  EXPECT_EQ(shift_spec.trainer.estimation.shots, 0);
  auto env = make_env(adjoint_spec);
  auto p1 = make_policy(adjoint_spec, *env);
  auto p2 = make_policy(shift_spec, *env);
  ReinforceTrainer adjoint(*env, *p1, adjoint_spec.trainer);
  ReinforceTrainer shifted(*env, *p2, shift_spec.trainer);
  const BatchReport a = adjoint.train_batch();
  const BatchReport b = shifted.train_batch();
  for (std::size_t i = 0; i < 3; ++i)
    ASSERT_EQ(adjoint.curve()[i].length, shifted.curve()[i].length) << i;
  EXPECT_LT((a.gradient - b.gradient).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(b.shots_used, 0);
}

TEST(ShotTraining, AnExactGradientWithShotsOrNoiseIsRefused) {
  RunRequest r = small_request();
  r.shots = 10;
  r.gradient = GradientMethod::adjoint;
  try {
    paper_run_spec(r);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("gradient 'adjoint' (exact) cannot be combined with shots = 10"));
  }
  r.shots.reset();
  r.noise = pqrl::quantum::NoiseModel::parse("depolarizing:0.01");
  EXPECT_THAT([&] { paper_run_spec(r); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                              HasSubstr("noise 'depolarizing:0.01'")));
  TrainerConfig c;
  c.estimation.shots = 5;
  EXPECT_THAT([&] { validate(c); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("gradient 'adjoint' (exact) cannot be combined with shots = 5")));
  c.gradient = GradientMethod::parameter_shift;
  c.estimation.shots = -2;
  EXPECT_THAT([&] { validate(c); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                        HasSubstr("shots -2 outside [0, 10000000]")));
  c.estimation.shots = 5;
  c.estimation.trajectories = 4;
  EXPECT_THAT([&] { validate(c); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                        HasSubstr("trajectories 4 apply only")));
  RunRequest d = small_request();
  d.model = "dnn";
  d.shots = 10;
  EXPECT_THAT([&] { paper_run_spec(d); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not to the dnn")));
  RunRequest z = small_request();
  z.shots = 0;
  EXPECT_THAT([&] { paper_run_spec(z); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                              HasSubstr("shots 0 must be at least 1")));
}

TEST(ShotTraining, RunDescriptionRoundTripsAndResumesExactly) {
  RunRequest r = small_request();
  const auto exact = to_json(paper_run_spec(r));
  EXPECT_FALSE(exact.at("trainer").contains("shots"));  // exact runs keep their run.json
  EXPECT_FALSE(exact.at("trainer").contains("gradient"));
  r.shots = 30;
  const RunSpec spec = paper_run_spec(r);
  const auto json = to_json(spec);
  EXPECT_EQ(json.at("trainer").at("shots"), 30);
  EXPECT_EQ(json.at("trainer").at("gradient"), "parameter-shift");
  EXPECT_EQ(json.at("trainer").at("noise"), "none");
  EXPECT_EQ(to_json(run_spec_from_json(json)), json);
  EXPECT_NE(run_settings_hash(spec), run_settings_hash(paper_run_spec(small_request())));
  auto bad = json;
  bad["trainer"]["shots"] = 1e9;
  EXPECT_THAT([&] { run_spec_from_json(bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("shots")));
  bad = json;
  bad["trainer"]["noise"] = "depolarizing:2";
  EXPECT_THROW(run_spec_from_json(bad), std::invalid_argument);

  // Resume after the first batch: the same run as uninterrupted.
  const Trained whole = train(spec, 1);
  auto env = make_env(spec);
  auto policy = make_policy(spec, *env);
  nlohmann::json checkpoint;
  {
    ReinforceTrainer first(*env, *policy, spec.trainer);
    first.train_batch();
    checkpoint = first.checkpoint_json();
  }
  ReinforceTrainer resumed(*env, *policy, spec.trainer);
  resumed.restore(checkpoint);
  resumed.run();
  expect_same_run(whole, {resumed.curve(), resumed.policy().parameters(), 0, 0});
}

TEST(NoisyTraining, SameSeedSameRunAndTheNoiseMatters) {
  RunRequest r = small_request();
  r.noise = pqrl::quantum::NoiseModel::parse("depolarizing:0.02");
  r.trajectories = 2;
  const RunSpec spec = paper_run_spec(r);
  EXPECT_EQ(spec.trainer.gradient, GradientMethod::parameter_shift);
  const Trained one = train(spec, 1);
  expect_same_run(one, train(spec, 2));
  EXPECT_EQ(one.shots_used, 0);
  RunRequest clean = small_request();
  clean.gradient = GradientMethod::parameter_shift;
  EXPECT_NE(one.parameters, train(paper_run_spec(clean), 1).parameters);
  // With shots under noise every shot is one trajectory; still seeded.
  r.trajectories.reset();
  r.shots = 5;
  r.episodes = 3;
  const RunSpec noisy_shots = paper_run_spec(r);
  expect_same_run(train(noisy_shots, 1), train(noisy_shots, 2));
  r.shots.reset();
  r.noise.reset();
  r.trajectories = 3;
  EXPECT_THAT([&] { paper_run_spec(r); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                              HasSubstr("trajectories 3 apply only under noise")));
}

}  // namespace
