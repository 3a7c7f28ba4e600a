#pragma once
/// \file
/// Boundary checks shared by the environments of envs/, so every environment words
/// its errors the same way ("CartPole-v1: action 3 outside [0, 2)").

#include <fmt/format.h>
#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string_view>

namespace pqrl::envs::detail {

/// Throws std::logic_error unless an episode is running (`running`).
inline void check_running(std::string_view where, bool running) {
  if (!running) {
    throw std::logic_error(
        fmt::format("{}: the episode has ended (or was never reset); call reset() first", where));
  }
}

/// Throws std::out_of_range unless 0 <= action < num_actions.
inline void check_action(std::string_view where, int action, int num_actions) {
  if (action < 0 || action >= num_actions) {
    throw std::out_of_range(
        fmt::format("{}: action {} outside [0, {})", where, action, num_actions));
  }
}

/// Throws std::invalid_argument unless `state` has `size` finite components.
inline void check_state(std::string_view where, const Eigen::VectorXd& state, Eigen::Index size) {
  if (state.size() != size) {
    throw std::invalid_argument(
        fmt::format("{}: state has {} components, expected {}", where, state.size(), size));
  }
  for (Eigen::Index i = 0; i < size; ++i) {
    if (!std::isfinite(state[i])) {
      throw std::invalid_argument(fmt::format("{}: state component {} is {}", where, i, state[i]));
    }
  }
}

/// Gymnasium's observations are float32 casts of the float64 state; widened back to
/// double, they compare equal to what Gymnasium returns. The float goes through a
/// volatile because GCC 12's SLP vectorizer at -O2 drops a double→float→double round
/// trip in Acrobot::observation (measured: 0.7 came back as 0.7, not 0.699999988).
inline double to_float32(double x) {
  volatile float rounded = static_cast<float>(x);
  return static_cast<double>(rounded);
}

}  // namespace pqrl::envs::detail
