#include "pqrl/envs/cliffwalk_pqc.hpp"

#include <cmath>

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

CliffwalkPqc::CliffwalkPqc(std::uint64_t pqc_seed, double margin, int path_length)
    : labeller_(PqcLabeller::from_seed(pqc_seed)), margin_(margin) {
  check_margin("Cliffwalk-PQC", labeller_, margin_);
  if (path_length < 1) {
    throw std::invalid_argument(
        fmt::format("Cliffwalk-PQC: path_length {} must be at least 1", path_length));
  }
  Rng rng(derive_seed(pqc_seed, 1));
  for (int i = 0; i < path_length; ++i) {
    path_.push_back(draw_pqc_state(labeller_, margin_, rng));
    correct_.push_back(labeller_.label(path_.back()[0], path_.back()[1]));
  }
}

Eigen::VectorXd CliffwalkPqc::reset(std::uint64_t) { return reset(); }

Eigen::VectorXd CliffwalkPqc::reset() {
  position_ = 0;
  running_ = true;
  return path_[0];
}

StepResult CliffwalkPqc::step(int action) {
  detail::check_running("Cliffwalk-PQC", running_);
  detail::check_action("Cliffwalk-PQC", action, 2);
  const auto length = static_cast<int>(path_.size());
  if (action != correct_[static_cast<std::size_t>(position_)]) {
    running_ = false;
    return {path_[static_cast<std::size_t>(position_)], -1.0, true, false};
  }
  const bool end = position_ + 1 == length;
  if (!end) ++position_;
  running_ = !end;
  return {path_[static_cast<std::size_t>(position_)], 1.0, end, false};
}

BoxSpace CliffwalkPqc::observation_space() const {
  return {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, pqc_state_range())};
}

Eigen::VectorXd CliffwalkPqc::state() const { return Eigen::VectorXd::Constant(1, position_); }

Eigen::VectorXd CliffwalkPqc::set_state(const Eigen::VectorXd& state) {
  constexpr const char* where = "Cliffwalk-PQC";
  detail::check_state(where, state, 1);
  const auto length = static_cast<double>(path_.size());
  if (state[0] < 0 || state[0] >= length || state[0] != std::floor(state[0])) {
    throw std::invalid_argument(fmt::format("{}: path index {} is not an integer in [0, {})", where,
                                            state[0], path_.size()));
  }
  position_ = static_cast<int>(state[0]);
  running_ = true;
  return path_[static_cast<std::size_t>(position_)];
}

}  // namespace pqrl::envs
