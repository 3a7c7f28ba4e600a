#pragma once
/// \file
/// Acrobot-v1, identical to Gymnasium's (classic_control/acrobot.py) with its default
/// "book" dynamics: one classical RK4 step over dt = 0.2 of the 5-vector
/// (θ1, θ2, θ̇1, θ̇2, torque), the same operation order in the derivatives and in the
/// RK4 sum, Gymnasium's pow(x, 2.0) squares (called through a non-constant exponent
/// so the compiler cannot turn them into x·x), angle wrapping into [−π, π] and
/// velocity clipping. Same float64 state and action → same float64 state and float32
/// observation, bit for bit.

#include <array>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"

namespace pqrl::envs {

/// Two links, the second joint actuated with torque −1, 0, +1 for actions 0, 1, 2.
/// State (θ1, θ2 [rad], θ̇1, θ̇2 [rad/s]); observation (cos θ1, sin θ1, cos θ2, sin θ2,
/// θ̇1, θ̇2) as float32. Reward −1 per step and 0 on the terminating step; terminated
/// when −cos θ1 − cos(θ1 + θ2) > 1. No time limit (make adds 500).
class Acrobot final : public Env {
 public:
  static constexpr double dt = 0.2;
  static constexpr double link_length_1 = 1.0;
  static constexpr double link_mass_1 = 1.0;
  static constexpr double link_mass_2 = 1.0;
  static constexpr double link_com_pos_1 = 0.5;
  static constexpr double link_com_pos_2 = 0.5;
  static constexpr double link_moi = 1.0;
  static constexpr double gravity = 9.8;
  static const double max_vel_1;  ///< 4π
  static const double max_vel_2;  ///< 9π
  static constexpr std::array<double, 3> available_torque{-1.0, 0.0, 1.0};

  /// Unseeded environment: its generator starts from seed 0 until reset(seed).
  Acrobot();

  std::string id() const override { return "Acrobot-v1"; }
  /// Each state component uniform in [−0.1, 0.1), rounded to float32 (as Gymnasium does).
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset / after termination, std::out_of_range for an action ∉
  /// {0, 1, 2}.
  StepResult step(int action) override;
  int num_actions() const override { return 3; }
  /// (±1, ±1, ±1, ±1, ±4π, ±9π) as float32.
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<Acrobot>(*this); }
  /// (θ1, θ2, θ̇1, θ̇2) in float64.
  Eigen::VectorXd state() const override;
  /// Any 4 finite components (neither wrapped nor clipped); throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  /// Gymnasium's _dsdt: the time derivative of (θ1, θ2, θ̇1, θ̇2, torque).
  static std::array<double, 5> derivatives(const std::array<double, 5>& s);

 private:
  Eigen::VectorXd observation() const;

  Rng rng_;
  std::array<double, 4> s_{};
  bool running_ = false;
};

}  // namespace pqrl::envs
