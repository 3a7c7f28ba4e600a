#pragma once
/// \file
/// MountainCar-v0, identical to Gymnasium's (classic_control/mountain_car.py): same
/// update order, clipping and left-wall rule, so the same float64 state and action
/// give the same float64 state and float32 observation bit for bit. Optionally with
/// the paper's modified reward (Table 1 of the supplementary, "−1 + height").

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"

namespace pqrl::envs {

/// Reward of MountainCar: Gymnasium's −1 per step, or the paper's −1 + height(p).
/// The paper (Table 1) only says "−1 + height"; our reading is height(p) =
/// 0.45·sin(3p) + 0.55, the curve Gymnasium draws the hill with (its `_height`),
/// evaluated at the position after the step, on every step including the terminating one.
enum class MountainCarReward { standard, height };

/// A car in a valley; actions 0, 1, 2 accelerate left, not at all, right.
/// State (position p ∈ [−1.2, 0.6], velocity v ∈ [−0.07, 0.07]); observation: the state
/// as float32. Terminated when p ≥ 0.5 and v ≥ 0. No time limit (make adds 200).
class MountainCar final : public Env {
 public:
  static constexpr double min_position = -1.2;
  static constexpr double max_position = 0.6;
  static constexpr double max_speed = 0.07;
  static constexpr double goal_position = 0.5;
  static constexpr double goal_velocity = 0.0;
  static constexpr double force = 0.001;
  static constexpr double gravity = 0.0025;

  /// Unseeded environment (generator at seed 0 until reset(seed)) with the given reward.
  explicit MountainCar(MountainCarReward reward = MountainCarReward::standard);

  /// The hill's height at position p: sin(3p)·0.45 + 0.55 (Gymnasium's `_height`).
  static double height(double position);

  std::string id() const override { return "MountainCar-v0"; }
  /// p uniform in [−0.6, −0.4), v = 0.
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset / after termination, std::out_of_range for an action ∉
  /// {0, 1, 2}.
  StepResult step(int action) override;
  int num_actions() const override { return 3; }
  /// [−1.2, 0.6] × [−0.07, 0.07] (as float32, like Gymnasium's Box).
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<MountainCar>(*this); }
  /// (p, v) in float64.
  Eigen::VectorXd state() const override;
  /// Any 2 finite components (not clipped); throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  MountainCarReward reward_variant() const { return reward_; }

 private:
  Eigen::VectorXd observation() const;

  MountainCarReward reward_;
  Rng rng_;
  double position_ = 0.0, velocity_ = 0.0;
  bool running_ = false;
};

}  // namespace pqrl::envs
