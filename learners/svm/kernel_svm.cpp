#include "pqrl/learners/svm/kernel_svm.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pqrl::learners::svm {

std::string to_string(PsdRepair repair) {
  switch (repair) {
    case PsdRepair::clip:
      return "clip";
    case PsdRepair::shift:
      return "shift";
    case PsdRepair::none:
      return "none";
  }
  return "none";
}

PsdRepair parse_psd_repair(const std::string& text) {
  if (text == "clip") return PsdRepair::clip;
  if (text == "shift") return PsdRepair::shift;
  if (text == "none") return PsdRepair::none;
  throw std::invalid_argument(
      fmt::format("parse_psd_repair: repair '{}' is not clip, shift or none", text));
}

RepairedGram repair_psd(const Eigen::MatrixXd& gram, PsdRepair repair) {
  if (gram.rows() == 0 || gram.rows() != gram.cols()) {
    throw std::invalid_argument(
        fmt::format("Gram matrix repair: matrix is {}x{}, not square", gram.rows(), gram.cols()));
  }
  if (!gram.allFinite()) throw std::invalid_argument("Gram matrix repair: non-finite entry");
  const Eigen::MatrixXd sym = (gram + gram.transpose()) / 2.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  RepairedGram out;
  out.repair = repair;
  out.min_eigenvalue_before = eig.eigenvalues().minCoeff();
  switch (repair) {
    case PsdRepair::clip:
      out.gram = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                 eig.eigenvectors().transpose();
      out.gram = (out.gram + out.gram.transpose()) / 2.0;  // exact symmetry for SMO
      out.min_eigenvalue_after = eig.eigenvalues().cwiseMax(0.0).minCoeff();
      break;
    case PsdRepair::shift: {
      const double shift = std::max(0.0, -out.min_eigenvalue_before);
      out.gram = sym;
      out.gram.diagonal().array() += shift;
      out.min_eigenvalue_after = out.min_eigenvalue_before + shift;
      break;
    }
    case PsdRepair::none:
      out.gram = sym;
      out.min_eigenvalue_after = out.min_eigenvalue_before;
      break;
  }
  out.frobenius_change = (out.gram - gram).norm();
  return out;
}

double dual_objective(const Eigen::MatrixXd& gram, const std::vector<int>& labels,
                      const Eigen::VectorXd& alpha) {
  Eigen::VectorXd ya(alpha.size());
  for (Eigen::Index i = 0; i < alpha.size(); ++i)
    ya[i] = labels[static_cast<std::size_t>(i)] * alpha[i];
  return 0.5 * ya.dot(gram * ya) - alpha.sum();
}

SvmSolution train_smo(const Eigen::MatrixXd& gram, const std::vector<int>& labels,
                      const SmoConfig& config) {
  const Eigen::Index n = gram.rows();
  if (n == 0 || gram.cols() != n || static_cast<std::size_t>(n) != labels.size()) {
    throw std::invalid_argument(fmt::format("kernel SVM: Gram matrix {}x{} for {} labels",
                                            gram.rows(), gram.cols(), labels.size()));
  }
  bool plus = false, minus = false;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 1 && labels[i] != -1) {
      throw std::invalid_argument(
          fmt::format("kernel SVM: label {} of point {} is neither +1 nor -1", labels[i], i));
    }
    (labels[i] > 0 ? plus : minus) = true;
  }
  if (!plus || !minus) throw std::invalid_argument("kernel SVM: the labels have a single class");
  if (!(config.c > 0.0) || !std::isfinite(config.c))
    throw std::invalid_argument(
        fmt::format("kernel SVM: C {} is not a finite value > 0", config.c));
  if (!(config.tolerance > 0.0))
    throw std::invalid_argument(fmt::format("kernel SVM: tolerance {} <= 0", config.tolerance));

  // LIBSVM's solver (Fan, Chen, Lin 2005), α = 0 start: ∇ = Qα − e = −e.
  constexpr double tau = 1e-12;
  const double C = config.c;
  std::vector<double> y(labels.begin(), labels.end());
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd G = Eigen::VectorXd::Constant(n, -1.0);
  auto upper = [&](Eigen::Index t) { return alpha[t] >= C; };
  auto lower = [&](Eigen::Index t) { return alpha[t] <= 0.0; };
  auto Q = [&](Eigen::Index a, Eigen::Index b) { return y[a] * y[b] * gram(a, b); };
  SvmSolution out;
  std::uint64_t it = 0;
  for (; it < config.max_iterations; ++it) {
    // i: the maximal violating index in I_up (largest −y_t ∇_t).
    double g_max = -std::numeric_limits<double>::infinity();
    Eigen::Index i = -1;
    for (Eigen::Index t = 0; t < n; ++t) {
      if (y[t] > 0 ? !upper(t) : !lower(t)) {
        if (-y[t] * G[t] >= g_max) {
          g_max = -y[t] * G[t];
          i = t;
        }
      }
    }
    // j: in I_low with −y_j∇_j < −y_i∇_i, the largest second-order decrease b²/a.
    double g_max2 = -std::numeric_limits<double>::infinity();
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index j = -1;
    for (Eigen::Index t = 0; t < n && i >= 0; ++t) {
      if (y[t] > 0 ? lower(t) : upper(t)) continue;
      const double yg = y[t] * G[t];  // = −(−y_t ∇_t)
      g_max2 = std::max(g_max2, yg);
      const double b = g_max + yg;
      if (b > 0.0) {
        double a = gram(i, i) + gram(t, t) - 2.0 * gram(i, t);
        if (a <= 0.0) a = tau;
        const double decrease = -(b * b) / a;
        if (decrease <= best) {
          best = decrease;
          j = t;
        }
      }
    }
    if (i < 0 || j < 0 || g_max + g_max2 < config.tolerance) {
      out.converged = true;
      break;
    }
    // The two-variable subproblem, clipped to the box (LIBSVM's update).
    const double ai = alpha[i], aj = alpha[j];
    if (y[i] != y[j]) {
      double a = gram(i, i) + gram(j, j) + 2.0 * Q(i, j);
      if (a <= 0.0) a = tau;
      const double delta = (-G[i] - G[j]) / a;
      const double diff = alpha[i] - alpha[j];
      alpha[i] += delta;
      alpha[j] += delta;
      if (diff > 0) {
        if (alpha[j] < 0) {
          alpha[j] = 0;
          alpha[i] = diff;
        }
      } else if (alpha[i] < 0) {
        alpha[i] = 0;
        alpha[j] = -diff;
      }
      if (diff > 0) {
        if (alpha[i] > C) {
          alpha[i] = C;
          alpha[j] = C - diff;
        }
      } else if (alpha[j] > C) {
        alpha[j] = C;
        alpha[i] = C + diff;
      }
    } else {
      double a = gram(i, i) + gram(j, j) - 2.0 * Q(i, j);
      if (a <= 0.0) a = tau;
      const double delta = (G[i] - G[j]) / a;
      const double sum = alpha[i] + alpha[j];
      alpha[i] -= delta;
      alpha[j] += delta;
      if (sum > C) {
        if (alpha[i] > C) {
          alpha[i] = C;
          alpha[j] = sum - C;
        }
      } else if (alpha[j] < 0) {
        alpha[j] = 0;
        alpha[i] = sum;
      }
      if (sum > C) {
        if (alpha[j] > C) {
          alpha[j] = C;
          alpha[i] = sum - C;
        }
      } else if (alpha[i] < 0) {
        alpha[i] = 0;
        alpha[j] = sum;
      }
    }
    const double di = alpha[i] - ai, dj = alpha[j] - aj;
    for (Eigen::Index t = 0; t < n; ++t) G[t] += Q(t, i) * di + Q(t, j) * dj;
  }
  out.iterations = it;
  // Bias: the mean of y_t∇_t over free α (the KKT equality there), else the middle
  // of the feasible interval (LIBSVM's ρ; f = Σ α y K − ρ).
  double ub = std::numeric_limits<double>::infinity(), lb = -ub, sum_free = 0.0;
  long free = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double yg = y[t] * G[t];
    if (upper(t)) {
      if (y[t] < 0)
        ub = std::min(ub, yg);
      else
        lb = std::max(lb, yg);
    } else if (lower(t)) {
      if (y[t] > 0)
        ub = std::min(ub, yg);
      else
        lb = std::max(lb, yg);
    } else {
      ++free;
      sum_free += yg;
    }
  }
  const double rho = free > 0 ? sum_free / static_cast<double>(free) : (ub + lb) / 2.0;
  out.bias = -rho;
  out.alpha = alpha;
  out.objective = dual_objective(gram, labels, alpha);
  out.support_vectors = static_cast<std::size_t>((alpha.array() > 0.0).count());
  return out;
}

}  // namespace pqrl::learners::svm
