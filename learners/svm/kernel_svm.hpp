#pragma once
/// \file
/// A standard soft-margin SVM on a precomputed kernel, for Liu et al.'s implicit
/// quantum SVM (Appendix J.1): the dual
///   min_α ½ αᵀQα − Σα,  Q_ij = y_i y_j K_ij,  0 ≤ α_i ≤ C,  Σ y_i α_i = 0,
/// solved by SMO with the second-order working-set selection of Fan, Chen and Lin
/// (JMLR 2005, "WSS2", as in LIBSVM), and the repair of a Gram matrix estimated from
/// shots, which is symmetric but in general not positive semi-definite (SMO's dual
/// is then not convex, and the solution not a maximum-margin one).

#include <Eigen/Dense>

#include <cstdint>
#include <string>
#include <vector>

namespace pqrl::learners::svm {

/// How a symmetric Gram matrix is made positive semi-definite.
enum class PsdRepair {
  /// The nearest PSD matrix in the Frobenius norm: V max(Λ, 0) Vᵀ (negative
  /// eigenvalues clipped to 0; Higham 1988 for a symmetric matrix).
  clip,
  /// K + |λ_min| I when λ_min < 0 (every eigenvalue shifted, eigenvectors kept).
  shift,
  /// Left as estimated.
  none,
};

/// "clip", "shift", "none".
std::string to_string(PsdRepair repair);
/// Inverse of to_string; throws std::invalid_argument naming the text.
PsdRepair parse_psd_repair(const std::string& text);

/// A repaired Gram matrix and what was done.
struct RepairedGram {
  Eigen::MatrixXd gram;
  PsdRepair repair = PsdRepair::none;
  /// The most negative (smallest) eigenvalue before repair.
  double min_eigenvalue_before = 0.0;
  /// The smallest eigenvalue after repair (≥ −1e-12·‖K‖ for clip and shift).
  double min_eigenvalue_after = 0.0;
  /// ‖K_repaired − K‖_F.
  double frobenius_change = 0.0;
};

/// Symmetrises K ((K + Kᵀ)/2) and repairs it with Eigen's SelfAdjointEigenSolver.
/// Throws std::invalid_argument for a non-square, empty or non-finite matrix.
RepairedGram repair_psd(const Eigen::MatrixXd& gram, PsdRepair repair);

/// SMO settings.
struct SmoConfig {
  /// Box constraint C > 0 (soft margin).
  double c = 1.0;
  /// Stop when max_{I_up} −y_t∇_t − min_{I_low} −y_t∇_t < tolerance (LIBSVM's ε).
  double tolerance = 1e-3;
  /// Iteration cap (each iteration updates one pair).
  std::uint64_t max_iterations = 10'000'000;
};

/// A trained dual: decision f(x) = Σ_i α_i y_i K(x_i, x) + bias.
struct SvmSolution {
  Eigen::VectorXd alpha;
  double bias = 0.0;
  /// ½ αᵀQα − Σα at the solution.
  double objective = 0.0;
  std::uint64_t iterations = 0;
  /// False when max_iterations stopped SMO before the tolerance was met.
  bool converged = false;
  /// Number of α_i > 0.
  std::size_t support_vectors = 0;
};

/// Trains on the Gram matrix K (N×N, symmetric) and labels y_i = ±1 (both present).
/// Throws std::invalid_argument for a size mismatch, a bad label, a single class,
/// C ≤ 0 or a non-positive tolerance (naming the value).
SvmSolution train_smo(const Eigen::MatrixXd& gram, const std::vector<int>& labels,
                      const SmoConfig& config);

/// The dual objective ½ αᵀQα − Σα for any α (for tests and reports).
double dual_objective(const Eigen::MatrixXd& gram, const std::vector<int>& labels,
                      const Eigen::VectorXd& alpha);

}  // namespace pqrl::learners::svm
