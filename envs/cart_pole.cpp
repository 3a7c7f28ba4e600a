#include "pqrl/envs/cart_pole.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

// Left to right as in Gymnasium: ((12 * 2) * π) / 360.
const double CartPole::theta_threshold_radians = 12 * 2 * std::numbers::pi / 360;

CartPole::CartPole() : rng_(0) {}

Eigen::VectorXd CartPole::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

Eigen::VectorXd CartPole::reset() {
  x_ = uniform(rng_, -0.05, 0.05);
  x_dot_ = uniform(rng_, -0.05, 0.05);
  theta_ = uniform(rng_, -0.05, 0.05);
  theta_dot_ = uniform(rng_, -0.05, 0.05);
  running_ = true;
  return observation();
}

StepResult CartPole::step(int action) {
  detail::check_running("CartPole-v1", running_);
  detail::check_action("CartPole-v1", action, 2);
  const double force = action == 1 ? force_mag : -force_mag;
  const double costheta = std::cos(theta_);
  const double sintheta = std::sin(theta_);
  // Gymnasium's expressions, operation for operation (np.square(v) is v * v).
  const double temp =
      (force + pole_mass_length * (theta_dot_ * theta_dot_) * sintheta) / total_mass;
  const double thetaacc = (gravity * sintheta - costheta * temp) /
                          (length * (4.0 / 3.0 - mass_pole * (costheta * costheta) / total_mass));
  const double xacc = temp - pole_mass_length * thetaacc * costheta / total_mass;
  // Explicit Euler: positions advance with the old velocities.
  x_ = x_ + tau * x_dot_;
  x_dot_ = x_dot_ + tau * xacc;
  theta_ = theta_ + tau * theta_dot_;
  theta_dot_ = theta_dot_ + tau * thetaacc;
  const bool terminated = x_ < -x_threshold || x_ > x_threshold ||
                          theta_ < -theta_threshold_radians || theta_ > theta_threshold_radians;
  running_ = !terminated;
  return {observation(), 1.0, terminated, false};
}

BoxSpace CartPole::observation_space() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd high(4);
  high << detail::to_float32(x_threshold * 2), inf, detail::to_float32(theta_threshold_radians * 2),
      inf;
  return {-high, high};
}

Eigen::VectorXd CartPole::state() const {
  Eigen::VectorXd s(4);
  s << x_, x_dot_, theta_, theta_dot_;
  return s;
}

Eigen::VectorXd CartPole::set_state(const Eigen::VectorXd& state) {
  detail::check_state("CartPole-v1", state, 4);
  x_ = state[0];
  x_dot_ = state[1];
  theta_ = state[2];
  theta_dot_ = state[3];
  running_ = true;
  return observation();
}

Eigen::VectorXd CartPole::observation() const {
  Eigen::VectorXd o(4);
  o << detail::to_float32(x_), detail::to_float32(x_dot_), detail::to_float32(theta_),
      detail::to_float32(theta_dot_);
  return o;
}

}  // namespace pqrl::envs
