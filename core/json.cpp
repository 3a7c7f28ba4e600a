#include "pqrl/core/json.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace pqrl {

nlohmann::json to_json_array(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

Eigen::VectorXd from_json_array(const nlohmann::json& j, const char* what,
                                Eigen::Index expected_size) {
  if (!j.is_array()) throw std::invalid_argument(fmt::format("'{}' is not a JSON array", what));
  if (expected_size >= 0 && static_cast<Eigen::Index>(j.size()) != expected_size) {
    throw std::invalid_argument(
        fmt::format("'{}' has {} entries, expected {}", what, j.size(), expected_size));
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) {
      throw std::invalid_argument(fmt::format("'{}'[{}] is not a number", what, i));
    }
    out[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return out;
}

}  // namespace pqrl
