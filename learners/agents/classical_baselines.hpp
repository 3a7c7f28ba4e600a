#pragma once
/// \file
/// The classical baselines of the separation experiment. Each sees exactly what a
/// classical agent sees (DlpObservation {x, label} and rewards), learns from the
/// labelled states it can infer within its step budget (collect_labelled_states),
/// and also absorbs the labelled states an episode shows (Deterministic-DLP's
/// training chain T) before it labels an unlabelled state.
///
/// - RandomAgent: π(+1|x) = 1/2 everywhere (V_rand).
/// - TabularAgent: memorises the label of every state it has met; random elsewhere.
/// - NearestNeighbourAgent: the label of the stored state closest in Hamming
///   distance on the n bits of x (n = bit length of p); ties to the earliest.
/// - LinearAgent: logistic regression on the ±1-encoded bits of x plus a bias,
///   trained by full-batch gradient descent (deterministic).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/agents/collect.hpp"

namespace pqrl::learners::agents {

/// The n = bit_length(p) lowest bits of x as ±1 (bit i at index i), n ≥ 1.
Eigen::VectorXd signed_bits(const dlp::BigInt& x, long num_bits);

/// Uniformly random actions.
class RandomAgent final : public Agent {
 public:
  std::string name() const override { return "random"; }
  void learn(envs::DlpEnv&, std::uint64_t, Rng&) override {}
  int act(const envs::DlpObservation&, Rng& rng) override {
    return static_cast<int>(uniform_below(rng, 2));
  }
  std::optional<double> probability_plus_one(const envs::DlpObservation&) override { return 0.5; }
};

/// Common frame of the learning baselines: learned examples plus the labelled
/// states of the current episode; the classifier is refitted lazily when new
/// examples arrived since the last fit.
class SupervisedBaseline : public Agent {
 public:
  /// `options` says how learn() gathers its examples.
  explicit SupervisedBaseline(CollectOptions options = {}) : options_(options) {}

  void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) override;
  void begin_episode() override;
  int act(const envs::DlpObservation& observation, Rng& rng) override;
  std::optional<double> probability_plus_one(const envs::DlpObservation& observation) override;

  /// Examples held now (learned ones, then this episode's).
  const std::vector<LabelledState>& examples() const { return examples_; }

 protected:
  /// Fits the classifier to `examples` (non-empty); `num_bits` is bit_length(p).
  virtual void fit(const std::vector<LabelledState>& examples, long num_bits) = 0;
  /// π(+1|x) of the fitted classifier: 1, 0, or 1/2 where it has no opinion.
  virtual double predict_plus_one(const dlp::BigInt& x) const = 0;

 private:
  void refit_if_needed();
  CollectOptions options_;
  std::vector<LabelledState> examples_;
  std::size_t num_learned_ = 0;
  long num_bits_ = 1;
  bool stale_ = true;
};

/// Memoriser: acts on seen states, random elsewhere.
class TabularAgent final : public SupervisedBaseline {
 public:
  std::string name() const override { return "tabular"; }

 protected:
  void fit(const std::vector<LabelledState>& examples, long num_bits) override;
  double predict_plus_one(const dlp::BigInt& x) const override;

 private:
  std::map<dlp::BigInt, int> table_;
};

/// 1-nearest neighbour in Hamming distance on the bits of x.
class NearestNeighbourAgent final : public SupervisedBaseline {
 public:
  std::string name() const override { return "nearest-neighbour"; }

 protected:
  void fit(const std::vector<LabelledState>& examples, long num_bits) override;
  double predict_plus_one(const dlp::BigInt& x) const override;

 private:
  std::vector<std::vector<std::uint64_t>> words_;
  std::vector<int> labels_;
  long num_bits_ = 1;
};

/// Hyper-parameters of LinearAgent.
struct LinearConfig {
  /// Gradient-descent iterations over the whole data set.
  int iterations = 100;
  /// Step size of gradient descent on the mean logistic loss.
  double learning_rate = 0.5;
  /// L2 penalty on the weights (not the bias).
  double l2 = 1e-3;
};

/// Logistic regression on the ±1 bits of x.
class LinearAgent final : public SupervisedBaseline {
 public:
  explicit LinearAgent(LinearConfig config = {}) : config_(config) {}
  std::string name() const override { return "linear"; }
  /// Weights (one per bit) after the last fit, then the bias as the last entry.
  const Eigen::VectorXd& weights() const { return weights_; }

 protected:
  void fit(const std::vector<LabelledState>& examples, long num_bits) override;
  double predict_plus_one(const dlp::BigInt& x) const override;

 private:
  LinearConfig config_;
  Eigen::VectorXd weights_;
  long num_bits_ = 1;
};

}  // namespace pqrl::learners::agents
