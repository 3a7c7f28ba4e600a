#include "pqrl/learners/agents/agent.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace pqrl::learners::agents {

EnvKind env_kind(const envs::DlpEnv& env) {
  const std::string id = env.id();
  if (id == "SL-DLP") return EnvKind::sl;
  if (id == "Cliffwalk-DLP") return EnvKind::cliffwalk;
  if (id == "Deterministic-DLP") return EnvKind::deterministic;
  throw std::invalid_argument(fmt::format("env_kind: unknown DLP environment id '{}'", id));
}

std::string_view env_kind_name(EnvKind kind) {
  switch (kind) {
    case EnvKind::sl:
      return "sl";
    case EnvKind::cliffwalk:
      return "cliffwalk";
    case EnvKind::deterministic:
      return "deterministic";
  }
  return "unknown";
}

EnvKind parse_env_kind(std::string_view name) {
  if (name == "sl") return EnvKind::sl;
  if (name == "cliffwalk") return EnvKind::cliffwalk;
  if (name == "deterministic") return EnvKind::deterministic;
  throw std::invalid_argument(
      fmt::format("parse_env_kind: unknown environment '{}' (expected sl, "
                  "cliffwalk or deterministic)",
                  name));
}

std::optional<int> label_from_reward(EnvKind kind, int action, double reward, bool labelled_state) {
  const int chosen = envs::label_of_action(action);
  auto bad = [&] {
    return std::invalid_argument(fmt::format("label_from_reward: reward {} impossible in {} DLP",
                                             reward, env_kind_name(kind)));
  };
  switch (kind) {
    case EnvKind::sl:
      if (reward == 1.0) return chosen;
      if (reward == -1.0) return -chosen;
      throw bad();
    case EnvKind::cliffwalk:
      if (reward == 0.0) return chosen;
      if (reward == -1.0) return -chosen;
      throw bad();
    case EnvKind::deterministic:
      // Training states show their label and reward nothing whatever the action.
      if (labelled_state) return std::nullopt;
      if (reward == 1.0) return chosen;
      if (reward == 0.0) return -chosen;
      throw bad();
  }
  throw bad();
}

envs::DlpStepResult BudgetedEnv::step(int action) {
  if (steps_ >= budget_) {
    throw std::logic_error(
        fmt::format("step budget: interaction budget of {} steps exhausted", budget_));
  }
  ++steps_;
  return env_.step(action);
}

std::optional<dlp::BigInt> BudgetedEnv::recorded_log(const dlp::BigInt&) const {
  return std::nullopt;
}

}  // namespace pqrl::learners::agents
