#pragma once
/// \file
/// Eigen vectors as JSON arrays, for checkpoints, models and results. nlohmann's
/// doubles print in shortest round-trip form, so a vector read back is bit-identical.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace pqrl {

/// JSON array of the vector's entries.
nlohmann::json to_json_array(const Eigen::VectorXd& v);

/// Vector from a JSON array of numbers; throws std::invalid_argument naming `what`
/// when it is not one (or has the wrong length, when expected_size ≥ 0).
Eigen::VectorXd from_json_array(const nlohmann::json& j, const char* what,
                                Eigen::Index expected_size = -1);

}  // namespace pqrl
