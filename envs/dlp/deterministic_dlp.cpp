#include "pqrl/envs/dlp/deterministic_dlp.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::envs {

DeterministicDlp::DeterministicDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s,
                                   DeterministicDlpConfig config)
    : ConceptEnv(make_concept("Deterministic-DLP", std::move(group), std::move(g), std::move(s))),
      config_(config) {
  if (config_.k < 1)
    throw std::invalid_argument(fmt::format("Deterministic-DLP: k {} < 1", config_.k));
  if (!(config_.gamma > 0.0 && config_.gamma <= 1.0))
    throw std::invalid_argument(
        fmt::format("Deterministic-DLP: gamma {} outside (0, 1]", config_.gamma));
  test_reward_ = std::pow(config_.gamma, -config_.k);
  if (!std::isfinite(test_reward_)) {
    throw std::invalid_argument(fmt::format(
        "Deterministic-DLP: the test reward gamma^-k = {}^-{} overflows a double; raise gamma "
        "or lower k",
        config_.gamma, config_.k));
  }
}

DlpObservation DeterministicDlp::reset(std::uint64_t seed) {
  Rng rng(seed);
  training_.clear();
  training_.reserve(static_cast<std::size_t>(config_.k));
  for (int j = 0; j < config_.k; ++j) training_.push_back(draw_point(rng));
  test_ = draw_point(rng);
  has_instance_ = true;
  position_ = 0;
  elapsed_ = 0;
  done_ = false;
  return observe();
}

DlpObservation DeterministicDlp::reset() {
  if (!has_instance_) return reset(0);
  // The position carries over: x_0 after a success, limbo after a failure.
  elapsed_ = 0;
  done_ = false;
  return observe();
}

DlpObservation DeterministicDlp::observe() const {
  if (position_ < config_.k) {
    const auto& point = training_[static_cast<std::size_t>(position_)];
    return {point.x, point.label};
  }
  if (position_ == config_.k) return {test_.x, 0};
  return {dlp::BigInt(0), 0};
}

DlpStepResult DeterministicDlp::step(int action) {
  if (done_) throw std::logic_error("Deterministic-DLP: the episode is over (call reset first)");
  const int label = label_of_action(action);  // throws std::out_of_range for a bad action
  DlpStepResult result;
  if (position_ < config_.k) {
    ++position_;
  } else if (position_ == config_.k) {
    if (label == test_.label) {
      result.reward = test_reward_;
      position_ = 0;
    } else {
      position_ = config_.k + 1;
    }
  }  // limbo loops with reward 0
  ++elapsed_;
  result.observation = observe();
  if (elapsed_ >= config_.k + 1) {
    result.truncated = true;
    done_ = true;
  }
  return result;
}

}  // namespace pqrl::envs
