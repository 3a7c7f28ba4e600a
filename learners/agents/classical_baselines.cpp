#include "pqrl/learners/agents/classical_baselines.hpp"

#include <NTL/ZZ.h>
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pqrl::learners::agents {

Eigen::VectorXd signed_bits(const dlp::BigInt& x, long num_bits) {
  if (num_bits < 1) {
    throw std::invalid_argument(fmt::format("signed_bits: num_bits {} < 1", num_bits));
  }
  Eigen::VectorXd bits(num_bits);
  for (long i = 0; i < num_bits; ++i) bits[i] = NTL::bit(x, i) ? 1.0 : -1.0;
  return bits;
}

// --- SupervisedBaseline ------------------------------------------------------

void SupervisedBaseline::learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) {
  num_bits_ = NTL::NumBits(env.p());
  examples_ = collect_labelled_states(env, step_budget, rng, options_);
  num_learned_ = examples_.size();
  stale_ = true;
}

void SupervisedBaseline::begin_episode() {
  if (examples_.size() != num_learned_) {
    examples_.resize(num_learned_);
    stale_ = true;
  }
}

void SupervisedBaseline::refit_if_needed() {
  if (stale_ && !examples_.empty()) fit(examples_, num_bits_);
  stale_ = false;
}

int SupervisedBaseline::act(const envs::DlpObservation& observation, Rng& rng) {
  if (observation.label != 0) {
    // A labelled training state: remember it; either action moves along the chain.
    examples_.push_back({observation.x, observation.label});
    stale_ = true;
    return static_cast<int>(uniform_below(rng, 2));
  }
  const double plus = observation.x == 0 ? 0.5 : *probability_plus_one(observation);
  if (plus == 1.0) return envs::action_plus_one;
  if (plus == 0.0) return envs::action_minus_one;
  return bernoulli(rng, plus) ? envs::action_plus_one : envs::action_minus_one;
}

std::optional<double> SupervisedBaseline::probability_plus_one(
    const envs::DlpObservation& observation) {
  if (observation.label != 0) return observation.label > 0 ? 1.0 : 0.0;
  refit_if_needed();
  if (examples_.empty()) return 0.5;
  return predict_plus_one(observation.x);
}

// --- TabularAgent ------------------------------------------------------------

void TabularAgent::fit(const std::vector<LabelledState>& examples, long) {
  table_.clear();
  // The latest label wins; in a DLP environment a state's label never changes.
  for (const auto& example : examples) table_[example.x] = example.label;
}

double TabularAgent::predict_plus_one(const dlp::BigInt& x) const {
  const auto it = table_.find(x);
  if (it == table_.end()) return 0.5;
  return it->second > 0 ? 1.0 : 0.0;
}

// --- NearestNeighbourAgent ---------------------------------------------------

namespace {
std::vector<std::uint64_t> bit_words(const dlp::BigInt& x, long num_bits) {
  std::vector<std::uint64_t> words(static_cast<std::size_t>((num_bits + 63) / 64), 0);
  for (long i = 0; i < num_bits; ++i) {
    if (NTL::bit(x, i)) words[static_cast<std::size_t>(i / 64)] |= std::uint64_t{1} << (i % 64);
  }
  return words;
}
}  // namespace

void NearestNeighbourAgent::fit(const std::vector<LabelledState>& examples, long num_bits) {
  num_bits_ = num_bits;
  words_.clear();
  labels_.clear();
  for (const auto& example : examples) {
    words_.push_back(bit_words(example.x, num_bits));
    labels_.push_back(example.label);
  }
}

double NearestNeighbourAgent::predict_plus_one(const dlp::BigInt& x) const {
  const auto query = bit_words(x, num_bits_);
  int best_distance = std::numeric_limits<int>::max();
  int best_label = 0;
  for (std::size_t j = 0; j < words_.size(); ++j) {
    int distance = 0;
    for (std::size_t w = 0; w < query.size(); ++w)
      distance += std::popcount(query[w] ^ words_[j][w]);
    if (distance < best_distance) {  // strict: ties go to the earliest example
      best_distance = distance;
      best_label = labels_[j];
    }
  }
  return best_label > 0 ? 1.0 : 0.0;
}

// --- LinearAgent -------------------------------------------------------------

void LinearAgent::fit(const std::vector<LabelledState>& examples, long num_bits) {
  num_bits_ = num_bits;
  const Eigen::Index m = static_cast<Eigen::Index>(examples.size());
  const Eigen::Index d = num_bits + 1;
  Eigen::MatrixXd features(m, d);
  Eigen::VectorXd targets(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    features.row(j).head(num_bits) =
        signed_bits(examples[static_cast<std::size_t>(j)].x, num_bits).transpose();
    features(j, num_bits) = 1.0;
    targets[j] = examples[static_cast<std::size_t>(j)].label > 0 ? 1.0 : 0.0;
  }
  weights_ = Eigen::VectorXd::Zero(d);
  for (int it = 0; it < config_.iterations; ++it) {
    const Eigen::VectorXd margins = features * weights_;
    Eigen::VectorXd residual(m);
    for (Eigen::Index j = 0; j < m; ++j)
      residual[j] = 1.0 / (1.0 + std::exp(-margins[j])) - targets[j];
    Eigen::VectorXd gradient = features.transpose() * residual / static_cast<double>(m);
    gradient.head(num_bits) += config_.l2 * weights_.head(num_bits);
    weights_ -= config_.learning_rate * gradient;
  }
}

double LinearAgent::predict_plus_one(const dlp::BigInt& x) const {
  const Eigen::VectorXd bits = signed_bits(x, num_bits_);
  const double margin = bits.dot(weights_.head(num_bits_)) + weights_[num_bits_];
  if (margin > 0.0) return 1.0;
  if (margin < 0.0) return 0.0;
  return 0.5;
}

}  // namespace pqrl::learners::agents
