#include "pqrl/learners/rl/reinforce.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "test_envs.hpp"

namespace {

using pqrl::Rng;
using pqrl::learners::policies::Activation;
using pqrl::learners::policies::DnnConfig;
using pqrl::learners::policies::DnnPolicy;
using pqrl::learners::rl::ReinforceTrainer;
using pqrl::learners::rl::TrainerConfig;
using pqrl::testing::Chain;
using pqrl::testing::RepeatedBandit;
using ::testing::HasSubstr;

/// Linear softmax policy z = W s + b (no hidden layer).
DnnPolicy linear_policy(Eigen::Index inputs, int actions, std::uint64_t seed) {
  Rng rng(seed);
  return DnnPolicy(DnnConfig{inputs, {}, actions, Activation::relu, 1.0}, rng);
}

TEST(DiscountedReturns, HandValues) {
  const auto g = pqrl::learners::rl::discounted_returns({1.0, 0.0, 2.0}, 0.5);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[2], 2.0);
  EXPECT_DOUBLE_EQ(g[1], 1.0);
  EXPECT_DOUBLE_EQ(g[0], 1.5);
  EXPECT_TRUE(pqrl::learners::rl::discounted_returns({}, 0.9).empty());
}

TEST(Reinforce, TwoArmedBanditConvergesToTheBetterArm) {
  RepeatedBandit env({0.3, 0.7}, 1, true);
  DnnPolicy policy = linear_policy(1, 2, 1);
  TrainerConfig config;
  config.episodes = 400;
  config.batch_size = 10;
  config.default_learning_rate = 0.1;
  config.seed = 7;
  ReinforceTrainer trainer(env, policy, config);
  trainer.run();
  Eigen::VectorXd probs;
  auto final_policy = trainer.policy().clone();
  final_policy->probabilities(Eigen::VectorXd::Ones(1), probs);
  EXPECT_GT(probs[1], 0.95);
  // The curve's mean of the last 10 is the running mean of the returns it lists.
  const auto& curve = trainer.curve();
  ASSERT_EQ(curve.size(), 400u);
  double sum = 0.0;
  for (std::size_t k = 390; k < 400; ++k) sum += curve[k].episode_return;
  EXPECT_DOUBLE_EQ(curve.back().mean_last_10, sum / 10.0);
  EXPECT_EQ(curve.back().episode, 400);
}

TEST(Reinforce, ChainConvergesToAlwaysRight) {
  Chain env;
  DnnPolicy policy = linear_policy(4, 2, 3);
  TrainerConfig config;
  config.episodes = 600;
  config.gamma = 0.9;
  config.default_learning_rate = 0.1;
  config.seed = 11;
  ReinforceTrainer trainer(env, policy, config);
  trainer.run();
  auto final_policy = trainer.policy().clone();
  Eigen::VectorXd probs;
  for (int s = 0; s < 3; ++s) {
    final_policy->probabilities(Chain::one_hot(s), probs);
    EXPECT_GT(probs[1], 0.9) << "state " << s;
  }
  // The optimal episode takes 3 steps and returns exactly 1.
  double length = 0.0;
  const auto& curve = trainer.curve();
  for (std::size_t k = curve.size() - 50; k < curve.size(); ++k) length += curve[k].length;
  EXPECT_LT(length / 50.0, 3.6);
  EXPECT_GE(curve.back().mean_last_10, 1.0);
}

/// Mean and the standard error of the mean of per-batch gradients (learning rate 0,
/// so every batch estimates the gradient at the same parameters).
struct GradientSample {
  Eigen::VectorXd mean;
  Eigen::VectorXd standard_error;
  Eigen::VectorXd batch_variance;
};

GradientSample sample_gradients(const pqrl::envs::Env& env, const DnnPolicy& policy,
                                TrainerConfig config) {
  config.default_learning_rate = 0.0;
  ReinforceTrainer trainer(env, policy, config);
  const long batches = trainer.num_batches();
  std::vector<Eigen::VectorXd> grads;
  for (long b = 0; b < batches; ++b) grads.push_back(trainer.train_batch().gradient);
  EXPECT_EQ(trainer.policy().parameters(), policy.parameters());
  GradientSample out;
  out.mean = Eigen::VectorXd::Zero(policy.num_parameters());
  for (const auto& g : grads) out.mean += g;
  out.mean /= static_cast<double>(batches);
  out.batch_variance = Eigen::VectorXd::Zero(policy.num_parameters());
  for (const auto& g : grads) out.batch_variance += (g - out.mean).cwiseProduct(g - out.mean);
  out.batch_variance /= static_cast<double>(batches - 1);
  out.standard_error = (out.batch_variance / static_cast<double>(batches)).cwiseSqrt();
  return out;
}

/// Linear softmax over a constant input [1] with logits (0.5, 0, -0.5):
/// parameters W (3) then b (3); ∂ log π(a)/∂W_k = ∂/∂b_k = δ_ak − π_k.
DnnPolicy fixed_three_arm_policy() {
  DnnPolicy policy = linear_policy(1, 3, 5);
  Eigen::VectorXd p(6);
  p << 0.5, 0.0, -0.5, 0.0, 0.0, 0.0;
  policy.set_parameters(p);
  return policy;
}

/// Closed form: ∇_k E[r] = π_k (m_k − Σ_a π_a m_a), for both W_k and b_k.
Eigen::VectorXd closed_form_gradient(const std::vector<double>& means) {
  Eigen::Vector3d z(0.5, 0.0, -0.5);
  Eigen::Vector3d pi = z.array().exp().matrix();
  pi /= pi.sum();
  double j = 0.0;
  for (int a = 0; a < 3; ++a) j += pi[a] * means[static_cast<std::size_t>(a)];
  Eigen::VectorXd g(6);
  for (int k = 0; k < 3; ++k) g[k] = g[k + 3] = pi[k] * (means[static_cast<std::size_t>(k)] - j);
  return g;
}

TEST(Reinforce, GradientEstimatorIsUnbiasedOnABernoulliBandit) {
  const std::vector<double> means = {0.2, 0.5, 0.9};
  RepeatedBandit env(means, 1, true);
  TrainerConfig config;
  config.episodes = 20000;
  config.batch_size = 100;
  config.seed = 99;
  const GradientSample s = sample_gradients(env, fixed_three_arm_policy(), config);
  const Eigen::VectorXd truth = closed_form_gradient(means);
  for (Eigen::Index k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(s.mean[k], truth[k], 4.5 * s.standard_error[k]) << "component " << k;
    EXPECT_LT(s.standard_error[k], 0.01);  // the sample is large enough to mean something
  }
}

TEST(Reinforce, BaselineKeepsTheEstimatorUnbiasedAndLowersItsVariance) {
  const std::vector<double> means = {0.2, 0.5, 0.9};
  RepeatedBandit env(means, 1, true);
  TrainerConfig config;
  config.episodes = 20000;
  config.batch_size = 100;
  config.seed = 99;
  const GradientSample plain = sample_gradients(env, fixed_three_arm_policy(), config);
  config.baseline = true;
  const GradientSample with_baseline = sample_gradients(env, fixed_three_arm_policy(), config);
  const Eigen::VectorXd truth = closed_form_gradient(means);
  for (Eigen::Index k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(with_baseline.mean[k], truth[k], 4.5 * with_baseline.standard_error[k])
        << "component " << k;
    // E[r²] ≈ 0.58 without a baseline against Var(r) + (m_a − J)² ≈ 0.3 with one.
    EXPECT_LT(with_baseline.batch_variance[k], 0.8 * plain.batch_variance[k]) << "component " << k;
  }
}

TEST(Reinforce, MultiStepEstimatorHasTheClosedFormExpectation) {
  // Three pulls with deterministic payoffs m_a and i.i.d. actions: only the k = t
  // terms of Σ_t ∇log π(a_t) Σ_{k≥t} γ^{k−t} r_k survive in expectation, so the
  // estimator's mean is 3·∇E[r] for every γ; for γ = 1 that is the true ∇J.
  const std::vector<double> means = {0.2, 0.5, 0.9};
  RepeatedBandit env(means, 3, false);
  const Eigen::VectorXd truth = 3.0 * closed_form_gradient(means);
  for (double gamma : {1.0, 0.5}) {
    TrainerConfig config;
    config.episodes = 20000;
    config.batch_size = 100;
    config.gamma = gamma;
    config.seed = 5;
    const GradientSample s = sample_gradients(env, fixed_three_arm_policy(), config);
    for (Eigen::Index k = 0; k < truth.size(); ++k) {
      EXPECT_NEAR(s.mean[k], truth[k], 4.5 * s.standard_error[k])
          << "gamma " << gamma << " component " << k;
      EXPECT_LT(s.standard_error[k], 0.02);
    }
  }
}

TrainerConfig rich_config() {
  TrainerConfig config;
  config.episodes = 60;
  config.batch_size = 5;
  config.gamma = 0.9;
  config.final_beta = 2.0;
  config.baseline = true;
  config.standardize_returns = true;
  config.default_learning_rate = 0.05;
  config.adam.amsgrad = true;
  config.seed = 2024;
  return config;
}

DnnPolicy small_net() {
  Rng rng(17);
  return DnnPolicy(DnnConfig{4, {4}, 2, Activation::tanh, 1.0}, rng);
}

void expect_same_run(const ReinforceTrainer& a, const ReinforceTrainer& b) {
  ASSERT_EQ(a.curve().size(), b.curve().size());
  for (std::size_t k = 0; k < a.curve().size(); ++k) {
    const auto& x = a.curve()[k];
    const auto& y = b.curve()[k];
    EXPECT_EQ(x.episode, y.episode);
    EXPECT_EQ(x.episode_return, y.episode_return) << "episode " << k + 1;
    EXPECT_EQ(x.length, y.length) << "episode " << k + 1;
    EXPECT_EQ(x.mean_last_10, y.mean_last_10);
    EXPECT_EQ(x.beta, y.beta);
  }
  EXPECT_EQ(a.policy().parameters(), b.policy().parameters());
  EXPECT_EQ(a.optimizer().state_json(), b.optimizer().state_json());
  EXPECT_EQ(a.baseline().coefficients(), b.baseline().coefficients());
}

TEST(Reinforce, SameSeedGivesTheSameCurveForAnyThreadCount) {
  Chain env;
  const DnnPolicy policy = small_net();
  TrainerConfig config = rich_config();
  ReinforceTrainer one(env, policy, config);
  one.run();
  config.threads = 3;
  ReinforceTrainer three(env, policy, config);
  three.run();
  expect_same_run(one, three);
  config.threads = 1;
  config.seed = 2025;
  ReinforceTrainer other(env, policy, config);
  other.run();
  EXPECT_NE(other.policy().parameters(), one.policy().parameters());
}

TEST(Reinforce, ResumeAfterKillEqualsTheUninterruptedRun) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("pqrl_reinforce_resume_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path file = dir / "checkpoint.json";
  Chain env;
  const DnnPolicy policy = small_net();
  const TrainerConfig config = rich_config();

  ReinforceTrainer uninterrupted(env, policy, config);
  uninterrupted.run();

  {
    // Killed after batch 7: the checkpoint on disk is the one of batch 6.
    ReinforceTrainer killed(env, policy, config);
    pqrl::learners::rl::RunOptions options;
    options.checkpoint_every_batches = 3;
    options.checkpoint_file = file;
    options.max_batches = 7;
    killed.run(options);
    EXPECT_EQ(killed.batches_done(), 7);
  }
  const auto checkpoint = pqrl::learners::rl::read_checkpoint(file);
  EXPECT_EQ(checkpoint.at("batches_done"), 6);
  EXPECT_EQ(checkpoint.at("curve").size(), 30u);

  TrainerConfig resumed_config = config;
  resumed_config.threads = 2;  // the thread count may change across a resume
  ReinforceTrainer resumed(env, small_net(), resumed_config);
  resumed.restore(checkpoint);
  EXPECT_EQ(resumed.episodes_done(), 30);
  resumed.run();
  expect_same_run(uninterrupted, resumed);
  fs::remove_all(dir);
}

TEST(Reinforce, RestoreRefusesACheckpointOfAnotherConfiguration) {
  Chain env;
  ReinforceTrainer a(env, small_net(), rich_config());
  a.train_batch();
  const auto checkpoint = a.checkpoint_json();
  TrainerConfig other = rich_config();
  other.gamma = 0.8;
  ReinforceTrainer b(env, small_net(), other);
  try {
    b.restore(checkpoint);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("gamma = 0.9, this run has 0.8"));
  }
  nlohmann::json broken = checkpoint;
  broken.erase("optimizer");
  ReinforceTrainer c(env, small_net(), rich_config());
  EXPECT_THROW(c.restore(broken), std::invalid_argument);
  EXPECT_EQ(c.episodes_done(), 0);  // a failed restore changes nothing
}

TEST(Reinforce, BetaIsAnnealedLinearlyFromOneToTheFinalValue) {
  Chain env;
  TrainerConfig config;
  config.episodes = 23;  // 5 batches of 5, the last one of 3
  config.batch_size = 5;
  config.final_beta = 3.0;
  ReinforceTrainer trainer(env, small_net(), config);
  EXPECT_EQ(trainer.num_batches(), 5);
  trainer.run();
  const double expected[] = {1.0, 1.5, 2.0, 2.5, 3.0};
  ASSERT_EQ(trainer.curve().size(), 23u);
  for (std::size_t k = 0; k < 23; ++k)
    EXPECT_DOUBLE_EQ(trainer.curve()[k].beta, expected[k / 5]) << k;
  EXPECT_DOUBLE_EQ(trainer.policy().beta(), 3.0);
  EXPECT_TRUE(trainer.finished());
  try {
    trainer.train_batch();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("REINFORCE: training has finished"));
  }
}

TEST(Reinforce, PerGroupLearningRatesReachTheOptimizer) {
  Chain env;
  TrainerConfig config;
  config.default_learning_rate = 0.3;
  config.learning_rates = {{"weights", 0.02}};
  ReinforceTrainer trainer(env, small_net(), config);
  EXPECT_EQ(trainer.optimizer().learning_rates(), Eigen::VectorXd::Constant(30, 0.02));
  config.learning_rates = {{"phi", 0.01}};
  try {
    ReinforceTrainer bad(env, small_net(), config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no parameter group 'phi' (groups: weights)"));
  }
}

TEST(Reinforce, RejectsBadConfigurationsAndMismatchedShapes) {
  Chain env;
  auto expect_bad = [&](TrainerConfig c, const std::string& message) {
    try {
      ReinforceTrainer t(env, small_net(), c);
      FAIL() << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  TrainerConfig c;
  c.batch_size = 0;
  expect_bad(c, "batch_size 0 must be at least 1");
  c = {};
  c.gamma = 1.5;
  expect_bad(c, "gamma 1.5 outside [0, 1]");
  c = {};
  c.observation_scale = Eigen::VectorXd::Ones(3);
  expect_bad(c, "observation_scale has 3 entries, expected 4");
  c = {};
  c.threads = 0;
  expect_bad(c, "threads 0 must be at least 1");
  try {
    ReinforceTrainer t(env, linear_policy(1, 2, 1), TrainerConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("Chain observes 4 components but the policy takes 1"));
  }
}

TEST(Reinforce, ObservationScaleDividesWhatThePolicySees) {
  // A linear policy (W, b) fed s / 0.5 = 2s acts exactly like (2W, b) fed s (scaling
  // by 2 is exact in floating point): same episodes, and the W-gradient of the first
  // is twice that of the second while the b-gradients agree.
  Chain env;
  TrainerConfig config;
  config.episodes = 10;
  config.batch_size = 10;
  config.seed = 3;
  DnnPolicy original = linear_policy(4, 2, 8);
  DnnPolicy doubled = original;
  Eigen::VectorXd p = original.parameters();
  p.head(8) *= 2.0;
  doubled.set_parameters(p);
  ReinforceTrainer plain(env, doubled, config);
  config.observation_scale = Eigen::VectorXd::Constant(4, 0.5);
  ReinforceTrainer scaled(env, original, config);
  const Eigen::VectorXd g_plain = plain.train_batch().gradient;
  const Eigen::VectorXd g_scaled = scaled.train_batch().gradient;
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(plain.curve()[k].length, scaled.curve()[k].length);
    EXPECT_EQ(plain.curve()[k].episode_return, scaled.curve()[k].episode_return);
  }
  EXPECT_EQ(g_scaled.head(8), 2.0 * g_plain.head(8));
  EXPECT_EQ(g_scaled.tail(2), g_plain.tail(2));
  EXPECT_NE(g_plain.head(8), Eigen::VectorXd::Zero(8));
}

}  // namespace
