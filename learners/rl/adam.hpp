#pragma once
/// \file
/// Adam (Kingma & Ba 2015) with one learning rate per parameter, so each parameter
/// group of a policy (φ, θ, λ, w; or a DNN's weights) gets its own rate. Optional
/// AMSGrad (Reddi et al. 2018; the TensorFlow Quantum tutorial uses it). The whole
/// state (moments, step count) serialises to JSON for checkpoints; nlohmann's
/// shortest round-trip doubles make a restore exact.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/core/json.hpp"
#include "pqrl/learners/policy.hpp"

namespace pqrl::learners::rl {

/// Adam's constants (defaults are Keras', which the paper's tooling used).
struct AdamConfig {
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-7;
  /// Use the running maximum of the second moment (AMSGrad).
  bool amsgrad = false;
};

/// Per-parameter learning rates from per-group rates: parameters of group g get
/// rates.at(g.name), groups absent from `rates` get `default_rate`. Throws
/// std::invalid_argument when `rates` names a group the policy does not have or a
/// rate is negative or not finite.
Eigen::VectorXd learning_rates_for(const std::vector<ParameterGroup>& groups,
                                   Eigen::Index num_parameters,
                                   const std::map<std::string, double>& rates, double default_rate);

/// Adam ascent/descent on a flat parameter vector.
class Adam {
 public:
  /// `learning_rates` has one entry per parameter. Throws std::invalid_argument for
  /// beta1, beta2 outside [0, 1) or epsilon ≤ 0.
  Adam(Eigen::VectorXd learning_rates, AdamConfig config = {});

  /// One step that decreases the objective whose gradient is `gradient`:
  /// m ← β1 m + (1−β1) g; v ← β2 v + (1−β2) g²; v̂max ← max(v̂max, v) (AMSGrad);
  /// p ← p − α (m / (1−β1^t)) / (√(v / (1−β2^t)) + ε).
  /// Throws std::invalid_argument on a size mismatch.
  void descend(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient);
  /// The same step on −gradient (maximises the objective).
  void ascend(Eigen::VectorXd& parameters, const Eigen::VectorXd& gradient);

  /// Number of steps taken.
  long steps() const { return t_; }
  const Eigen::VectorXd& learning_rates() const { return rates_; }

  /// {"t", "m", "v", "v_max"}; the rates and constants are configuration, not state.
  nlohmann::json state_json() const;
  /// Restores a state_json(); all or nothing. Throws std::invalid_argument
  /// "CONTEXT: field 'optimizer.…' …" when a field is missing, unknown, mistyped or
  /// of the wrong size, t < 0, a moment is not finite or a second moment negative.
  void restore_state(const nlohmann::json& state, std::string_view context = "checkpoint");

 private:
  Eigen::VectorXd rates_;
  AdamConfig config_;
  Eigen::VectorXd m_;
  Eigen::VectorXd v_;
  Eigen::VectorXd v_max_;
  long t_ = 0;
};

}  // namespace pqrl::learners::rl
