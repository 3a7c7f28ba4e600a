#include "pqrl/envs/env.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace pqrl::envs {

Eigen::VectorXd EnvProperties<Eigen::VectorXd>::state() const {
  throw std::logic_error(fmt::format("environment: {} does not expose its state", id()));
}

Eigen::VectorXd EnvProperties<Eigen::VectorXd>::set_state(const Eigen::VectorXd&) {
  throw std::logic_error(fmt::format("environment: {} does not support setting its state", id()));
}

}  // namespace pqrl::envs
