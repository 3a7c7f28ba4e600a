#include "pqrl/envs/dlp/sl_dlp.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace pqrl::envs {

SlDlp::SlDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s, SlDlpConfig config)
    : ConceptEnv(make_concept("SL-DLP", std::move(group), std::move(g), std::move(s))),
      config_(config) {
  check_unit_interval("SL-DLP", "gamma", config_.gamma);
  if (config_.horizon < 1)
    throw std::invalid_argument(fmt::format("SL-DLP: horizon {} < 1", config_.horizon));
}

DlpObservation SlDlp::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

DlpObservation SlDlp::reset() {
  current_ = draw_point(rng_);
  elapsed_ = 0;
  done_ = false;
  return {current_.x, 0};
}

DlpStepResult SlDlp::step(int action) {
  if (done_) throw std::logic_error("SL-DLP: the episode is over (call reset first)");
  const int label = label_of_action(action);  // throws std::out_of_range for a bad action
  DlpStepResult result;
  result.reward = label == current_.label ? 1.0 : -1.0;
  ++elapsed_;
  if (elapsed_ >= config_.horizon) {
    result.terminated = true;
    done_ = true;
    result.observation = {current_.x, 0};
  } else {
    current_ = draw_point(rng_);
    result.observation = {current_.x, 0};
  }
  return result;
}

}  // namespace pqrl::envs
