#pragma once
/// \file
/// The value-function baseline of REINFORCE: a linear regression of the return G_t
/// on features of (s_t, t), b(s, t) = c · φ(s, t) with
/// φ(s, t) = (s, s∘s, τ, τ², τ³, 1), τ = t / 100 (the feature set of rllab's
/// LinearFeatureBaseline). It is refitted by ridge regression after every batch and
/// used on the *next* batch, so a batch's baseline never depends on its own actions
/// and the policy-gradient estimate stays unbiased.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <vector>

namespace pqrl::learners::rl {

/// Linear baseline b(s, t) = c · φ(s, t); zero until the first fit.
class LinearBaseline {
 public:
  /// For observations of length `input_dim` (≥ 1; else std::invalid_argument).
  explicit LinearBaseline(Eigen::Index input_dim);

  /// Number of features: 2·input_dim + 4.
  Eigen::Index num_features() const { return coefficients_.size(); }
  /// Writes φ(s, t) into `features` (resized).
  void features(const Eigen::VectorXd& s, int t, Eigen::VectorXd& features) const;
  /// b(s, t).
  double predict(const Eigen::VectorXd& s, int t) const;

  /// Least squares on the rows of X (one per visited step) against targets y, with a
  /// ridge term 1e-5·I raised tenfold (up to 5 times) until the normal equations
  /// solve to finite values. Throws std::invalid_argument on mismatched shapes.
  void fit(const Eigen::MatrixXd& features, const Eigen::VectorXd& targets);

  const Eigen::VectorXd& coefficients() const { return coefficients_; }
  /// Restores coefficients (checkpoints); throws std::invalid_argument on a size mismatch.
  void set_coefficients(const Eigen::VectorXd& coefficients);

 private:
  Eigen::Index input_dim_;
  Eigen::VectorXd coefficients_;
};

}  // namespace pqrl::learners::rl
