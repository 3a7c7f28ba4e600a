#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pqrl/dlp/dlog.hpp"

namespace pqrl::envs {

CliffwalkDlp::CliffwalkDlp(dlp::Group group, dlp::BigInt g, dlp::BigInt s,
                           CliffwalkDlpConfig config)
    : ConceptEnv(make_concept("Cliffwalk-DLP", std::move(group), std::move(g), std::move(s))),
      config_(config) {
  check_unit_interval("Cliffwalk-DLP", "delta", config_.delta);
  check_unit_interval("Cliffwalk-DLP", "gamma", config_.gamma);
  if (config_.horizon && *config_.horizon < 1) {
    throw std::invalid_argument(fmt::format("Cliffwalk-DLP: horizon {} < 1", *config_.horizon));
  }
}

DlpObservation CliffwalkDlp::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

DlpObservation CliffwalkDlp::reset() {
  current_ = draw_point(rng_);
  elapsed_ = 0;
  done_ = false;
  return {current_.x, 0};
}

std::optional<DlogPrecomputationCost> CliffwalkDlp::precomputation_cost() const {
  if (!config_.precomputation) return std::nullopt;
  return config_.precomputation->cost;
}

int CliffwalkDlp::label_of_state(const dlp::BigInt& x) {
  if (auto y = recorded_log(x)) return concept_.label_of_log(*y);
  if (!config_.precomputation && needs_dlog_precomputation(concept_.group(), concept_.g())) {
    config_.precomputation = std::make_shared<const DlogPrecomputation>(
        cached_dlog_precomputation(concept_.group(), concept_.g(), {}));
  }
  dlp::DlogOptions options;
  options.budget = config_.max_group_operations_per_log;
  options.seed = solved_;  // any seed gives the same (checked) log; only the work differs
  if (config_.precomputation) options.table = config_.precomputation->table.get();
  const auto result = dlp::solve_dlog(concept_.group(), concept_.g(), x, options);
  labelling_work_ += result.work;
  if (!result.y) {
    throw std::runtime_error(
        fmt::format("Cliffwalk-DLP: log_g({}) needs more than {} group operations (p = "
                    "{}); use delta = 1, a smooth "
                    "p - 1, or a larger max_group_operations_per_log",
                    dlp::to_string(x), config_.max_group_operations_per_log, dlp::to_string(p())));
  }
  ++solved_;
  record(x, *result.y);
  return concept_.label_of_log(*result.y);
}

DlpStepResult CliffwalkDlp::step(int action) {
  if (done_) throw std::logic_error("Cliffwalk-DLP: the episode is over (call reset first)");
  const int label = label_of_action(action);  // throws std::out_of_range for a bad action
  DlpStepResult result;
  ++elapsed_;
  if (label != current_.label) {
    // Death: reward −1, the episode ends in the current state.
    result.reward = -1.0;
    result.terminated = true;
    result.observation = {current_.x, 0};
  } else {
    result.reward = 0.0;
    if (bernoulli(rng_, config_.delta)) {
      ++slips_;
      current_ = draw_point(rng_);
    } else {
      dlp::BigInt next = current_.x + 1;
      if (next == p()) next = 1;  // circular boundary: p−1 → 1
      const int next_label = label_of_state(next);
      current_ = {std::move(next), next_label};
    }
    result.observation = {current_.x, 0};
  }
  if (!result.terminated && config_.horizon && elapsed_ >= *config_.horizon)
    result.truncated = true;
  done_ = result.done();
  return result;
}

}  // namespace pqrl::envs
