#include "pqrl/envs/dlp/dlp_env.hpp"

#include <fmt/format.h>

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

}  // namespace pqrl::envs
