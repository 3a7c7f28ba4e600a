#include "pqrl/envs/mountain_car.hpp"

#include <algorithm>
#include <cmath>

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

namespace {
// np.clip(v, lo, hi) for finite v.
double clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
}  // namespace

MountainCar::MountainCar(MountainCarReward reward) : reward_(reward), rng_(0) {}

double MountainCar::height(double position) { return std::sin(3 * position) * 0.45 + 0.55; }

Eigen::VectorXd MountainCar::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

Eigen::VectorXd MountainCar::reset() {
  position_ = uniform(rng_, -0.6, -0.4);
  velocity_ = 0.0;
  running_ = true;
  return observation();
}

StepResult MountainCar::step(int action) {
  detail::check_running("MountainCar-v0", running_);
  detail::check_action("MountainCar-v0", action, 3);
  // Gymnasium: velocity += (action - 1) * force + cos(3 * position) * (-gravity),
  // i.e. the two terms are summed first; then clip, move, clip, left wall.
  velocity_ = velocity_ + ((action - 1) * force + std::cos(3 * position_) * (-gravity));
  velocity_ = clip(velocity_, -max_speed, max_speed);
  position_ = position_ + velocity_;
  position_ = clip(position_, min_position, max_position);
  if (position_ == min_position && velocity_ < 0) velocity_ = 0.0;
  const bool terminated = position_ >= goal_position && velocity_ >= goal_velocity;
  running_ = !terminated;
  const double reward = reward_ == MountainCarReward::standard ? -1.0 : -1.0 + height(position_);
  return {observation(), reward, terminated, false};
}

BoxSpace MountainCar::observation_space() const {
  Eigen::VectorXd low(2), high(2);
  low << detail::to_float32(min_position), detail::to_float32(-max_speed);
  high << detail::to_float32(max_position), detail::to_float32(max_speed);
  return {low, high};
}

Eigen::VectorXd MountainCar::state() const {
  Eigen::VectorXd s(2);
  s << position_, velocity_;
  return s;
}

Eigen::VectorXd MountainCar::set_state(const Eigen::VectorXd& state) {
  detail::check_state("MountainCar-v0", state, 2);
  position_ = state[0];
  velocity_ = state[1];
  running_ = true;
  return observation();
}

Eigen::VectorXd MountainCar::observation() const {
  Eigen::VectorXd o(2);
  o << detail::to_float32(position_), detail::to_float32(velocity_);
  return o;
}

}  // namespace pqrl::envs
