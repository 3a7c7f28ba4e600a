#pragma once
// Test-local environments with known optima and closed-form policy gradients.
#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"

namespace pqrl::testing {

/// A K-armed bandit played `horizon` times per episode. The observation is the
/// constant [1]; arm a pays 1 with probability means[a] (bernoulli) or exactly
/// means[a] (deterministic). The episode terminates after `horizon` pulls.
class RepeatedBandit final : public envs::Env {
 public:
  RepeatedBandit(std::vector<double> means, int horizon, bool bernoulli)
      : means_(std::move(means)), horizon_(horizon), bernoulli_(bernoulli) {}

  std::string id() const override { return "RepeatedBandit"; }
  Eigen::VectorXd reset(std::uint64_t seed) override {
    rng_ = Rng(seed);
    return reset();
  }
  Eigen::VectorXd reset() override {
    t_ = 0;
    live_ = true;
    return Eigen::VectorXd::Ones(1);
  }
  envs::StepResult step(int action) override {
    if (!live_) throw std::logic_error("RepeatedBandit: episode ended");
    if (action < 0 || action >= num_actions())
      throw std::out_of_range(fmt::format("RepeatedBandit: action {}", action));
    envs::StepResult r;
    r.observation = Eigen::VectorXd::Ones(1);
    r.reward = bernoulli_
                   ? (pqrl::bernoulli(rng_, means_[static_cast<std::size_t>(action)]) ? 1.0 : 0.0)
                   : means_[static_cast<std::size_t>(action)];
    r.terminated = ++t_ >= horizon_;
    live_ = !r.terminated;
    return r;
  }
  int num_actions() const override { return static_cast<int>(means_.size()); }
  envs::BoxSpace observation_space() const override {
    return {Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)};
  }
  std::unique_ptr<envs::Env> clone() const override {
    return std::make_unique<RepeatedBandit>(*this);
  }

 private:
  std::vector<double> means_;
  int horizon_;
  bool bernoulli_;
  Rng rng_{0};
  int t_ = 0;
  bool live_ = false;
};

/// A chain of 4 states with one-hot observations, start in state 0. Action 1 moves
/// right; action 0 moves left (staying in state 0, where it pays a small lure of
/// 0.05). Entering state 3 pays 1 and terminates. Truncated after 20 steps.
/// With γ = 0.9 the optimum is "always right" (return 0.9² = 0.81 discounted; the
/// best lure-only policy collects 0.05·(1 − 0.9²⁰)/0.1 ≈ 0.44).
class Chain final : public envs::Env {
 public:
  std::string id() const override { return "Chain"; }
  Eigen::VectorXd reset(std::uint64_t) override { return reset(); }
  Eigen::VectorXd reset() override {
    pos_ = 0;
    t_ = 0;
    live_ = true;
    return observe();
  }
  envs::StepResult step(int action) override {
    if (!live_) throw std::logic_error("Chain: episode ended");
    if (action < 0 || action > 1) throw std::out_of_range(fmt::format("Chain: action {}", action));
    envs::StepResult r;
    if (action == 1) {
      ++pos_;
    } else if (pos_ == 0) {
      r.reward = 0.05;
    } else {
      --pos_;
    }
    if (pos_ == 3) {
      r.reward = 1.0;
      r.terminated = true;
    }
    r.truncated = ++t_ >= 20;
    live_ = !r.done();
    r.observation = observe();
    return r;
  }
  int num_actions() const override { return 2; }
  envs::BoxSpace observation_space() const override {
    return {Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)};
  }
  std::unique_ptr<envs::Env> clone() const override { return std::make_unique<Chain>(*this); }

  static Eigen::VectorXd one_hot(int pos) {
    Eigen::VectorXd o = Eigen::VectorXd::Zero(4);
    o[pos] = 1.0;
    return o;
  }

 private:
  Eigen::VectorXd observe() const { return one_hot(pos_); }
  int pos_ = 0;
  int t_ = 0;
  bool live_ = false;
};

}  // namespace pqrl::testing
