#include "pqrl/envs/sl_pqc.hpp"

#include "pqrl/envs/checks.hpp"

namespace pqrl::envs {

SlPqc::SlPqc(std::uint64_t pqc_seed, double margin)
    : SlPqc(PqcLabeller::from_seed(pqc_seed), margin) {}

SlPqc::SlPqc(PqcLabeller labeller, double margin)
    : labeller_(std::move(labeller)), margin_(margin), rng_(0) {
  check_margin("SL-PQC", labeller_, margin_);
}

Eigen::VectorXd SlPqc::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

Eigen::VectorXd SlPqc::reset() {
  const auto drawn = draw_labelled_pqc_state(labeller_, margin_, rng_);
  s_ = drawn.s;
  label_ = drawn.label;
  running_ = true;
  return s_;
}

StepResult SlPqc::step(int action) {
  detail::check_running("SL-PQC", running_);
  detail::check_action("SL-PQC", action, 2);
  const double reward = action == label_ ? 1.0 : -1.0;
  const auto drawn = draw_labelled_pqc_state(labeller_, margin_, rng_);
  s_ = drawn.s;
  label_ = drawn.label;
  return {s_, reward, false, false};
}

BoxSpace SlPqc::observation_space() const {
  return {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, pqc_state_range())};
}

Eigen::VectorXd SlPqc::set_state(const Eigen::VectorXd& state) {
  detail::check_state("SL-PQC", state, 2);
  s_ = state;
  label_ = labeller_.label(s_[0], s_[1]);
  running_ = true;
  return s_;
}

}  // namespace pqrl::envs
