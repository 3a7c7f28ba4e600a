#include "pqrl/learners/rl/baseline.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>

#include <stdexcept>

namespace pqrl::learners::rl {

LinearBaseline::LinearBaseline(Eigen::Index input_dim) : input_dim_(input_dim) {
  if (input_dim < 1) {
    throw std::invalid_argument(
        fmt::format("baseline: input_dim {} must be at least 1", input_dim));
  }
  coefficients_ = Eigen::VectorXd::Zero(2 * input_dim + 4);
}

void LinearBaseline::features(const Eigen::VectorXd& s, int t, Eigen::VectorXd& out) const {
  if (s.size() != input_dim_) {
    throw std::invalid_argument(
        fmt::format("baseline: input of length {}, expected {}", s.size(), input_dim_));
  }
  out.resize(num_features());
  out.head(input_dim_) = s;
  out.segment(input_dim_, input_dim_) = s.cwiseProduct(s);
  const double tau = static_cast<double>(t) / 100.0;
  out[2 * input_dim_] = tau;
  out[2 * input_dim_ + 1] = tau * tau;
  out[2 * input_dim_ + 2] = tau * tau * tau;
  out[2 * input_dim_ + 3] = 1.0;
}

double LinearBaseline::predict(const Eigen::VectorXd& s, int t) const {
  Eigen::VectorXd phi;
  features(s, t, phi);
  return coefficients_.dot(phi);
}

void LinearBaseline::fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  if (x.cols() != num_features() || x.rows() != y.size()) {
    throw std::invalid_argument(
        fmt::format("baseline: {}x{} features and {} targets, expected {} columns", x.rows(),
                    x.cols(), y.size(), num_features()));
  }
  if (x.rows() == 0) return;
  const Eigen::MatrixXd gram = x.transpose() * x;
  const Eigen::VectorXd rhs = x.transpose() * y;
  double ridge = 1e-5;
  for (int attempt = 0; attempt < 5; ++attempt, ridge *= 10.0) {
    Eigen::MatrixXd a = gram;
    a.diagonal().array() += ridge;
    const Eigen::VectorXd c = a.ldlt().solve(rhs);
    if (c.allFinite()) {
      coefficients_ = c;
      return;
    }
  }
}

void LinearBaseline::set_coefficients(const Eigen::VectorXd& coefficients) {
  if (coefficients.size() != num_features()) {
    throw std::invalid_argument(
        fmt::format("baseline: {} coefficients, expected {}", coefficients.size(), num_features()));
  }
  coefficients_ = coefficients;
}

}  // namespace pqrl::learners::rl
