#include "pqrl/envs/env.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace pqrl::envs {

Eigen::VectorXd Env::state() const {
  throw std::logic_error(fmt::format("environment: {} does not expose its state", id()));
}

Eigen::VectorXd Env::set_state(const Eigen::VectorXd&) {
  throw std::logic_error(fmt::format("environment: {} does not support setting its state", id()));
}

Eigen::VectorXd TimeLimit::set_state(const Eigen::VectorXd& state) {
  Eigen::VectorXd observation = env_->set_state(state);
  elapsed_ = 0;
  done_ = false;
  return observation;
}

TimeLimit::TimeLimit(std::unique_ptr<Env> env, int max_steps)
    : env_(std::move(env)), max_steps_(max_steps) {
  if (!env_) throw std::invalid_argument("time limit: null environment");
  if (max_steps < 1) {
    throw std::invalid_argument(
        fmt::format("time limit: max_steps {} must be at least 1", max_steps));
  }
}

Eigen::VectorXd TimeLimit::reset(std::uint64_t seed) {
  elapsed_ = 0;
  done_ = false;
  return env_->reset(seed);
}

Eigen::VectorXd TimeLimit::reset() {
  elapsed_ = 0;
  done_ = false;
  return env_->reset();
}

StepResult TimeLimit::step(int action) {
  if (done_) {
    throw std::logic_error(fmt::format(
        "time limit: episode of {} has ended (or was never reset); call reset()", env_->id()));
  }
  StepResult result = env_->step(action);
  ++elapsed_;
  if (elapsed_ >= max_steps_) result.truncated = true;
  done_ = result.done();
  return result;
}

std::unique_ptr<Env> TimeLimit::clone() const {
  auto copy = std::make_unique<TimeLimit>(env_->clone(), max_steps_);
  copy->elapsed_ = elapsed_;
  copy->done_ = done_;
  return copy;
}

}  // namespace pqrl::envs
