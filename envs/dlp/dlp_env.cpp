#include "pqrl/envs/dlp/dlp_env.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::envs {

int label_of_action(int action) {
  if (action == action_plus_one) return +1;
  if (action == action_minus_one) return -1;
  throw std::out_of_range(fmt::format("label_of_action: action {} outside [0, 2)", action));
}

int action_of_label(int label) {
  if (label == +1) return action_plus_one;
  if (label == -1) return action_minus_one;
  throw std::invalid_argument(fmt::format("action_of_label: label {} is neither +1 nor -1", label));
}

std::string_view dlp_kind_name(DlpKind kind) {
  switch (kind) {
    case DlpKind::sl:
      return "sl";
    case DlpKind::cliffwalk:
      return "cliffwalk";
    case DlpKind::deterministic:
      return "deterministic";
  }
  return "unknown";
}

std::string_view dlp_kind_id(DlpKind kind) {
  switch (kind) {
    case DlpKind::sl:
      return "SL-DLP-v0";
    case DlpKind::cliffwalk:
      return "Cliffwalk-DLP-v0";
    case DlpKind::deterministic:
      return "Deterministic-DLP-v0";
  }
  return "unknown";
}

DlpKind parse_dlp_kind(std::string_view name) {
  for (auto kind : {DlpKind::sl, DlpKind::cliffwalk, DlpKind::deterministic}) {
    if (name == dlp_kind_id(kind) || name == dlp_kind_name(kind)) return kind;
  }
  throw std::invalid_argument(
      fmt::format("unknown environment '{}' (expected SL-DLP-v0, Cliffwalk-DLP-v0, "
                  "Deterministic-DLP-v0, or their short names sl, cliffwalk, deterministic)",
                  name));
}

std::optional<int> label_from_reward(DlpKind kind, int action, double reward, bool labelled_state) {
  const int chosen = label_of_action(action);
  auto bad = [&] {
    return std::invalid_argument(fmt::format("label_from_reward: reward {} impossible in {} DLP",
                                             reward, dlp_kind_name(kind)));
  };
  switch (kind) {
    case DlpKind::sl:
      if (reward == 1.0) return chosen;
      if (reward == -1.0) return -chosen;
      throw bad();
    case DlpKind::cliffwalk:
      if (reward == 0.0) return chosen;
      if (reward == -1.0) return -chosen;
      throw bad();
    case DlpKind::deterministic:
      // Training states show their label and reward nothing whatever the action.
      if (labelled_state) return std::nullopt;
      // A correct answer earns γ^(−k) ≥ 1 (1 for γ = 1), a wrong one 0.
      if (reward >= 1.0 && std::isfinite(reward)) return chosen;
      if (reward == 0.0) return -chosen;
      throw bad();
  }
  throw bad();
}

}  // namespace pqrl::envs
