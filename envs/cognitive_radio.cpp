#include "pqrl/envs/cognitive_radio.hpp"

#include <cmath>

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

CognitiveRadio::CognitiveRadio(int num_channels, int max_collisions)
    : num_channels_(num_channels), max_collisions_(max_collisions) {
  if (num_channels < 2) {
    throw std::invalid_argument(
        fmt::format("CognitiveRadio: {} channels; need at least 2", num_channels));
  }
  if (max_collisions < 0) {
    throw std::invalid_argument(fmt::format(
        "CognitiveRadio: max_collisions {} is negative (0 means no limit)", max_collisions));
  }
}

Eigen::VectorXd CognitiveRadio::reset(std::uint64_t) { return reset(); }

Eigen::VectorXd CognitiveRadio::reset() {
  t_ = 0;
  collisions_ = 0;
  running_ = true;
  return observation();
}

StepResult CognitiveRadio::step(int action) {
  detail::check_running("CognitiveRadio", running_);
  detail::check_action("CognitiveRadio", action, num_channels_);
  const bool collision = action == occupied_channel();
  if (collision) ++collisions_;
  ++t_;
  const bool terminated = max_collisions_ > 0 && collisions_ >= max_collisions_;
  running_ = !terminated;
  return {observation(), collision ? -1.0 : 1.0, terminated, false};
}

BoxSpace CognitiveRadio::observation_space() const {
  return {Eigen::VectorXd::Zero(num_channels_), Eigen::VectorXd::Ones(num_channels_)};
}

Eigen::VectorXd CognitiveRadio::state() const {
  Eigen::VectorXd s(2);
  s << static_cast<double>(t_), static_cast<double>(collisions_);
  return s;
}

Eigen::VectorXd CognitiveRadio::set_state(const Eigen::VectorXd& state) {
  constexpr const char* where = "CognitiveRadio";
  detail::check_state(where, state, 2);
  for (Eigen::Index i = 0; i < 2; ++i) {
    if (state[i] < 0 || state[i] != std::floor(state[i]) || state[i] > 1e15) {
      throw std::invalid_argument(fmt::format(
          "{}: state component {} is {}, not a non-negative integer", where, i, state[i]));
    }
  }
  if (state[1] > state[0]) {
    throw std::invalid_argument(
        fmt::format("{}: {} collisions in only {} steps", where, state[1], state[0]));
  }
  if (max_collisions_ > 0 && state[1] >= max_collisions_) {
    throw std::invalid_argument(fmt::format("{}: {} collisions already reach the limit {}", where,
                                            state[1], max_collisions_));
  }
  t_ = static_cast<long long>(state[0]);
  collisions_ = static_cast<long long>(state[1]);
  running_ = true;
  return observation();
}

Eigen::VectorXd CognitiveRadio::observation() const {
  Eigen::VectorXd o = Eigen::VectorXd::Zero(num_channels_);
  o[occupied_channel()] = 1.0;
  return o;
}

}  // namespace pqrl::envs
