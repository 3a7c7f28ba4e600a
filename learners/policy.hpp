#pragma once
/// \file
/// The one policy interface shared by PQC (SOFTMAX and RAW) and DNN policies, so a
/// single REINFORCE trainer drives them all. Parameters are one flat vector,
/// partitioned into named groups (PQC: "phi", "theta", "lambda", "w"; DNN:
/// "weights") so a trainer can give each group its own learning rate.

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "pqrl/core/random.hpp"

namespace pqrl::learners {

/// A named slice [offset, offset + size) of a policy's flat parameter vector.
struct ParameterGroup {
  std::string name;
  Eigen::Index offset = 0;
  Eigen::Index size = 0;
};

/// A stochastic policy π(a|s) over actions {0, …, num_actions()-1} for real inputs s.
/// Methods are non-const because implementations reuse internal workspaces
/// (no allocation per call); use clone() to give each thread its own policy.
class Policy {
 public:
  virtual ~Policy() = default;

  /// Number of actions.
  virtual int num_actions() const = 0;
  /// Length of the input vector s.
  virtual Eigen::Index input_dim() const = 0;
  /// Length of the flat parameter vector.
  virtual Eigen::Index num_parameters() const = 0;
  /// Partition of the flat parameter vector into named groups, in order.
  virtual std::vector<ParameterGroup> parameter_groups() const = 0;
  /// The flat parameter vector.
  virtual const Eigen::VectorXd& parameters() const = 0;
  /// Replaces the parameters; throws std::invalid_argument on a size mismatch.
  virtual void set_parameters(const Eigen::VectorXd& parameters) = 0;

  /// Writes π(·|s) into `probabilities` (resized to num_actions()).
  /// Throws std::invalid_argument when s has the wrong length.
  virtual void probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) = 0;

  /// Writes ∇ log π(a|s) with respect to the flat parameters into `gradient`
  /// (resized to num_parameters()) and returns log π(a|s). Throws
  /// std::out_of_range for a bad action, std::invalid_argument for a bad input,
  /// std::domain_error where π(a|s) = 0 (log π undefined).
  virtual double grad_log_prob(const Eigen::VectorXd& s, int action, Eigen::VectorXd& gradient) = 0;

  /// Whether the policy has an inverse temperature β (SOFTMAX policies do).
  virtual bool has_beta() const { return false; }
  /// Current β; 1 for policies without one.
  virtual double beta() const { return 1.0; }
  /// Sets β (annealing); throws std::logic_error for policies without one.
  virtual void set_beta(double beta);

  /// Independent copy (parameters and configuration; fresh workspaces).
  virtual std::unique_ptr<Policy> clone() const = 0;
};

/// Draws an action from π(·|s); `probabilities` is a reusable buffer that holds π(·|s) afterwards.
int sample_action(Policy& policy, const Eigen::VectorXd& s, Rng& rng,
                  Eigen::VectorXd& probabilities);

}  // namespace pqrl::learners
