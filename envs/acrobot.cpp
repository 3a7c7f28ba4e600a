#include "pqrl/envs/acrobot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

namespace {

constexpr double pi = std::numbers::pi;

// Gymnasium squares with Python's/numpy's `x**2`, i.e. the C library's pow(x, 2.0),
// which is not always bit-identical to x*x. Reading the exponent through a volatile
// keeps GCC from rewriting the call into a multiplication.
double gym_square(double x) {
  volatile double two = 2.0;
  return std::pow(x, two);
}

// Gymnasium's wrap(x, m, M): shift by M − m until x lies in [m, M].
double wrap(double x, double m, double big_m) {
  const double diff = big_m - m;
  while (x > big_m) x = x - diff;
  while (x < m) x = x + diff;
  return x;
}

// Gymnasium's bound(x, m, M) = min(max(x, m), M).
double bound(double x, double m, double big_m) { return std::min(std::max(x, m), big_m); }

}  // namespace

const double Acrobot::max_vel_1 = 4 * pi;
const double Acrobot::max_vel_2 = 9 * pi;

Acrobot::Acrobot() : rng_(0) {}

Eigen::VectorXd Acrobot::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

Eigen::VectorXd Acrobot::reset() {
  for (double& component : s_) component = detail::to_float32(uniform(rng_, -0.1, 0.1));
  running_ = true;
  return observation();
}

std::array<double, 5> Acrobot::derivatives(const std::array<double, 5>& s) {
  const double m1 = link_mass_1;
  const double m2 = link_mass_2;
  const double l1 = link_length_1;
  const double lc1 = link_com_pos_1;
  const double lc2 = link_com_pos_2;
  const double i1 = link_moi;
  const double i2 = link_moi;
  const double g = gravity;
  const double a = s[4];
  const double theta1 = s[0];
  const double theta2 = s[1];
  const double dtheta1 = s[2];
  const double dtheta2 = s[3];
  // Gymnasium's expressions, evaluated left to right exactly as Python does.
  const double d1 = m1 * gym_square(lc1) +
                    m2 * (gym_square(l1) + gym_square(lc2) + 2 * l1 * lc2 * std::cos(theta2)) + i1 +
                    i2;
  const double d2 = m2 * (gym_square(lc2) + l1 * lc2 * std::cos(theta2)) + i2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * gym_square(dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;
  // The "book" dynamics (Gymnasium's default book_or_nips = "book").
  const double ddtheta2 =
      (a + d2 / d1 * phi1 - m2 * l1 * lc2 * gym_square(dtheta1) * std::sin(theta2) - phi2) /
      (m2 * gym_square(lc2) + i2 - gym_square(d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0};
}

StepResult Acrobot::step(int action) {
  detail::check_running("Acrobot-v1", running_);
  detail::check_action("Acrobot-v1", action, 3);
  const std::array<double, 5> y0{s_[0], s_[1], s_[2], s_[3],
                                 available_torque[static_cast<std::size_t>(action)]};
  // Gymnasium's rk4 over t = [0, dt]: dt = t[1] − t[0], dt2 = dt / 2.0,
  // y = y0 + dt / 6.0 * (k1 + 2 k2 + 2 k3 + k4), elementwise and left to right.
  const double h = dt - 0.0;
  const double h2 = h / 2.0;
  auto shifted = [&y0](double c, const std::array<double, 5>& k) {
    std::array<double, 5> y{};
    for (std::size_t i = 0; i < 5; ++i) y[i] = y0[i] + c * k[i];
    return y;
  };
  const auto k1 = derivatives(y0);
  const auto k2 = derivatives(shifted(h2, k1));
  const auto k3 = derivatives(shifted(h2, k2));
  const auto k4 = derivatives(shifted(h, k3));
  const double sixth = h / 6.0;
  std::array<double, 4> ns{};
  for (std::size_t i = 0; i < 4; ++i) {
    ns[i] = y0[i] + sixth * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  ns[0] = wrap(ns[0], -pi, pi);
  ns[1] = wrap(ns[1], -pi, pi);
  ns[2] = bound(ns[2], -max_vel_1, max_vel_1);
  ns[3] = bound(ns[3], -max_vel_2, max_vel_2);
  s_ = ns;
  const bool terminated = -std::cos(s_[0]) - std::cos(s_[1] + s_[0]) > 1.0;
  running_ = !terminated;
  return {observation(), terminated ? 0.0 : -1.0, terminated, false};
}

BoxSpace Acrobot::observation_space() const {
  Eigen::VectorXd high(6);
  high << 1.0, 1.0, 1.0, 1.0, detail::to_float32(max_vel_1), detail::to_float32(max_vel_2);
  return {-high, high};
}

Eigen::VectorXd Acrobot::state() const {
  Eigen::VectorXd s(4);
  s << s_[0], s_[1], s_[2], s_[3];
  return s;
}

Eigen::VectorXd Acrobot::set_state(const Eigen::VectorXd& state) {
  detail::check_state("Acrobot-v1", state, 4);
  for (std::size_t i = 0; i < 4; ++i) s_[i] = state[static_cast<Eigen::Index>(i)];
  running_ = true;
  return observation();
}

Eigen::VectorXd Acrobot::observation() const {
  Eigen::VectorXd o(6);
  o << detail::to_float32(std::cos(s_[0])), detail::to_float32(std::sin(s_[0])),
      detail::to_float32(std::cos(s_[1])), detail::to_float32(std::sin(s_[1])),
      detail::to_float32(s_[2]), detail::to_float32(s_[3]);
  return o;
}

}  // namespace pqrl::envs
