#include "pqrl/learners/svm/simulation_oracle.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pqrl/dlp/dlog.hpp"

namespace pqrl::learners::svm {

using dlp::BigInt;

SimulationOracle::SimulationOracle(dlp::Group group, BigInt g)
    : group_(std::move(group)), g_(std::move(g)) {
  if (!group_.is_generator(g_)) {
    throw std::domain_error(
        fmt::format("simulation oracle: g = {} does not generate Z_p^* (p = {})",
                    dlp::to_string(g_), dlp::to_string(group_.p())));
  }
}

void SimulationOracle::attach_environment(const envs::DlpEnv& env) {
  if (env.p() != group_.p() || env.g() != g_) {
    throw std::invalid_argument(
        fmt::format("simulation oracle: environment group (p = "
                    "{}, g = {}) differs from the "
                    "oracle's (p = {}, g = {})",
                    dlp::to_string(env.p()), dlp::to_string(env.g()), dlp::to_string(group_.p()),
                    dlp::to_string(g_)));
  }
  env_ = &env;
}

void SimulationOracle::remember(const dlp::LabelledSample& sample) {
  remembered_[sample.point.x] = sample.log.y % group_.order();
}

void SimulationOracle::enable_solver(std::uint64_t max_group_operations) {
  solver_budget_ = max_group_operations;
}

std::optional<BigInt> SimulationOracle::try_log(const BigInt& x) const {
  group_.check_element(x, "simulation oracle", "x");
  if (env_ != nullptr) {
    if (auto y = envs::SimulationOracleAccess::recorded_log(*env_, x)) return *y;
  }
  if (auto it = remembered_.find(x); it != remembered_.end()) return it->second;
  if (solver_budget_) return dlp::dlog_with_budget(group_, g_, x, *solver_budget_);
  return std::nullopt;
}

BigInt SimulationOracle::log(const BigInt& x) const {
  if (auto y = try_log(x)) return *y;
  throw std::domain_error(
      fmt::format("simulation oracle: no source knows log_g({}) (not recorded "
                  "by the environment, not "
                  "remembered, solver {})",
                  dlp::to_string(x), solver_budget_ ? "over its budget" : "disabled"));
}

}  // namespace pqrl::learners::svm
