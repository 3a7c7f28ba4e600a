#pragma once
/// \file
/// CartPole-v1, identical to Gymnasium's (classic_control/cartpole.py): the same
/// constants, the explicit Euler integrator in the same operation order, the same
/// thresholds. Given the same float64 state and action, step() returns the same
/// float64 state and float32 observation as Gymnasium, bit for bit (the build uses
/// no FP contraction). Reset draws come from our own Rng, not numpy's.

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"

namespace pqrl::envs {

/// A pole hinged on a cart; action 0 pushes the cart left (−10 N), action 1 right.
/// State (x [m], ẋ [m/s], θ [rad], θ̇ [rad/s]); observation: the state as float32.
/// Reward 1 on every step, the terminating one included; terminated when |x| > 2.4
/// or |θ| > 12° (24π/360 rad). No time limit (make("CartPole-v1") adds 500).
class CartPole final : public Env {
 public:
  static constexpr double gravity = 9.8;
  static constexpr double mass_cart = 1.0;
  static constexpr double mass_pole = 0.1;
  static constexpr double total_mass = mass_pole + mass_cart;
  /// Half the pole's length [m].
  static constexpr double length = 0.5;
  static constexpr double pole_mass_length = mass_pole * length;
  static constexpr double force_mag = 10.0;
  /// Integration step [s].
  static constexpr double tau = 0.02;
  static constexpr double x_threshold = 2.4;
  /// 12 degrees, computed as Gymnasium does: 12 * 2 * π / 360.
  static const double theta_threshold_radians;

  /// Unseeded environment: its generator starts from seed 0 until reset(seed).
  CartPole();

  std::string id() const override { return "CartPole-v1"; }
  /// Each state component uniform in [−0.05, 0.05).
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset / after termination, std::out_of_range for an action ∉
  /// {0, 1}.
  StepResult step(int action) override;
  int num_actions() const override { return 2; }
  /// Gymnasium's bounds: (±4.8, ±∞, ±24π/360·2, ±∞).
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<CartPole>(*this); }
  /// (x, ẋ, θ, θ̇) in float64.
  Eigen::VectorXd state() const override;
  /// Any 4 finite components; throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

 private:
  Eigen::VectorXd observation() const;

  Rng rng_;
  double x_ = 0.0, x_dot_ = 0.0, theta_ = 0.0, theta_dot_ = 0.0;
  bool running_ = false;
};

}  // namespace pqrl::envs
