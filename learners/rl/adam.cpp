#include "pqrl/learners/rl/adam.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pqrl/core/json_read.hpp"

namespace pqrl::learners::rl {

Eigen::VectorXd learning_rates_for(const std::vector<ParameterGroup>& groups,
                                   Eigen::Index num_parameters,
                                   const std::map<std::string, double>& rates,
                                   double default_rate) {
  auto check = [](double rate, const std::string& name) {
    if (!(rate >= 0.0) || !std::isfinite(rate)) {
      throw std::invalid_argument(fmt::format(
          "learning_rates_for: learning rate {} of group '{}' must be finite and ≥ 0", rate, name));
    }
  };
  check(default_rate, "(default)");
  for (const auto& [name, rate] : rates) {
    check(rate, name);
    bool found = false;
    for (const auto& g : groups) found = found || g.name == name;
    if (!found) {
      std::string names;
      for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
      throw std::invalid_argument(fmt::format(
          "learning_rates_for: the policy has no parameter group '{}' (groups: {})", name, names));
    }
  }
  Eigen::VectorXd out = Eigen::VectorXd::Constant(num_parameters, default_rate);
  for (const auto& g : groups) {
    const auto it = rates.find(g.name);
    if (it != rates.end()) out.segment(g.offset, g.size).setConstant(it->second);
  }
  return out;
}

Adam::Adam(Eigen::VectorXd learning_rates, AdamConfig config)
    : rates_(std::move(learning_rates)), config_(config) {
  if (!(config.beta1 >= 0.0 && config.beta1 < 1.0) ||
      !(config.beta2 >= 0.0 && config.beta2 < 1.0)) {
    throw std::invalid_argument(
        fmt::format("Adam: beta1 {} and beta2 {} must lie in [0, 1)", config.beta1, config.beta2));
  }
  if (!(config.epsilon > 0.0)) {
    throw std::invalid_argument(fmt::format("Adam: epsilon {} must be positive", config.epsilon));
  }
  m_ = Eigen::VectorXd::Zero(rates_.size());
  v_ = Eigen::VectorXd::Zero(rates_.size());
  v_max_ = Eigen::VectorXd::Zero(rates_.size());
}

void Adam::descend(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient) {
  if (parameters.size() != rates_.size() || gradient.size() != rates_.size()) {
    throw std::invalid_argument(
        fmt::format("Adam: {} parameters and {} gradient entries, expected {}", parameters.size(),
                    gradient.size(), rates_.size()));
  }
  ++t_;
  const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(t_));
  const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(t_));
  for (Eigen::Index i = 0; i < rates_.size(); ++i) {
    const double g = gradient[i];
    m_[i] = config_.beta1 * m_[i] + (1.0 - config_.beta1) * g;
    v_[i] = config_.beta2 * v_[i] + (1.0 - config_.beta2) * (g * g);
    double v = v_[i];
    if (config_.amsgrad) {
      v_max_[i] = std::max(v_max_[i], v_[i]);
      v = v_max_[i];
    }
    parameters[i] -= rates_[i] * (m_[i] / c1) / (std::sqrt(v / c2) + config_.epsilon);
  }
}

void Adam::ascend(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient) {
  const Eigen::VectorXd negated = -gradient;
  descend(parameters, negated);
}

nlohmann::json Adam::state_json() const {
  return {{"t", t_},
          {"m", to_json_array(m_)},
          {"v", to_json_array(v_)},
          {"v_max", to_json_array(v_max_)}};
}

void Adam::restore_state(const nlohmann::json& state, std::string_view context) {
  const std::string where(context);
  const Eigen::Index n = rates_.size();
  JsonFields f(state, where, "optimizer");
  const long t = f.required<long>("t", 0, std::numeric_limits<long>::max());
  // Moments: finite; second moments (running means of g², and their maximum) ≥ 0.
  const auto moments = [&](const char* key, bool non_negative) {
    const auto v = f.required<Eigen::VectorXd>(key);
    if (v.size() != n) f.fail(key, fmt::format("has {} entries, expected {}", v.size(), n));
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!std::isfinite(v[i]) || (non_negative && v[i] < 0.0)) {
        pqrl::detail::json_fail(
            where, fmt::format("field '{}[{}]' = {} must be finite{}", f.path_of(key), i, v[i],
                               non_negative ? " and >= 0" : ""));
      }
    }
    return v;
  };
  Eigen::VectorXd m = moments("m", false);
  Eigen::VectorXd v = moments("v", true);
  Eigen::VectorXd v_max = moments("v_max", true);
  f.finish();
  m_ = std::move(m);
  v_ = std::move(v);
  v_max_ = std::move(v_max);
  t_ = t;
}

}  // namespace pqrl::learners::rl
