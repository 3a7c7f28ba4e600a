#pragma once
/// \file
/// Liu et al.'s implicit quantum SVM (Appendix J.1): the kernel
///   k(x, x′) = |⟨φ(x)|φ(x′)⟩|²,  |φ(x)⟩ the feature state of Eq. (17),
/// estimated from R shots per entry, repaired to positive semi-definite, and a
/// standard soft-margin SVM trained on it (kernel_svm.hpp).
///
/// Costs, as on a device. The N feature states are evolved once each (N state
/// evolutions, not N²); each of the N(N−1)/2 off-diagonal entries is estimated from
/// R shots (K ~ Binomial(R, k), entry K/R; the swap or inversion test's success
/// probability is the overlap); the diagonal is 1 without measurement. A prediction
/// evolves φ(x) once and estimates its kernel with every support vector.
///
/// In log space |φ(x)⟩ is uniform over the images of [log x, log x + 2^k), so
/// k(x, x′) = (|I|/2^k)², I the cyclic intersection of two such intervals: non-zero
/// only for |log x − log x′| < 2^k. The analytic engine reads the logs from the
/// SimulationOracle; the state-vector engine builds the sparse states (n ≤ 20).
/// A prediction visits only the support vectors within 2^k of x in log space (the
/// others' entries are exactly 0 and cost no randomness), but is charged for all.
///
/// Seeds: entry (i, j), i < j, of the training Gram matrix draws from
/// Rng(derive_seed(seed, i·N + j)), so the matrix does not depend on the order of
/// evaluation; predictions draw from the generator the caller passes.

#include <Eigen/Dense>

#include <cstdint>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/kernel_svm.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"
#include "pqrl/learners/svm/state_vector_engine.hpp"

namespace pqrl::learners::svm {

/// What the implicit SVM spent on the (simulated) device.
struct KernelCost {
  /// Feature states prepared, |φ(x)⟩ = U(x)|0⟩.
  std::uint64_t state_evolutions = 0;
  /// Kernel entries estimated (each from R shots).
  std::uint64_t kernel_entries = 0;
  /// Circuit evaluations in all: R × kernel_entries.
  std::uint64_t shots = 0;
};

/// Settings of the implicit quantum SVM.
struct QuantumKernelConfig {
  /// k of the feature states (1 ≤ k, 2^k ≤ (p−1)/2).
  long k = 1;
  /// R shots per kernel entry; 0: the exact kernel.
  std::uint64_t shots = 0;
  OverlapEngine engine = OverlapEngine::analytic;
  PsdRepair repair = PsdRepair::clip;
  SmoConfig smo{};
  std::uint64_t seed = 0;
};

/// The feature states of a set of points, each prepared once, and their overlaps.
class FeatureStates {
 public:
  /// An empty set.
  FeatureStates() = default;
  /// Prepares |φ(x)⟩ for each x (x ∈ [1, p−1]); the analytic engine reads log_g x
  /// from `oracle`, the state-vector engine builds the sparse state from x and g.
  /// Throws as QsvmGeometry and StateVectorEngine do, std::domain_error when the
  /// oracle does not know a log.
  FeatureStates(const SimulationOracle& oracle, const std::vector<dlp::BigInt>& xs, long k,
                OverlapEngine engine);
  std::size_t size() const { return size_; }
  /// |⟨φ(x_i)|φ(x_j)⟩|², exact.
  double overlap(std::size_t i, std::size_t j) const;
  /// |⟨φ(x_i)|φ(y)⟩|² for a state y of another set prepared with the same settings.
  double overlap(std::size_t i, const FeatureStates& other, std::size_t j) const;
  /// The indices i (ascending) whose overlap with state j of `other` may be non-zero:
  /// all of them for the state-vector engine; for the analytic engine on machine words
  /// those with |log x_i − log y| < 2^k (cyclically), found by binary search. Every
  /// other overlap is exactly 0 (and its shot estimate 0, drawing nothing).
  std::vector<std::size_t> candidates(const FeatureStates& other, std::size_t j) const;

 private:
  OverlapEngine engine_ = OverlapEngine::analytic;
  std::size_t size_ = 0;
  long k_ = 1;
  dlp::BigInt order_;
  std::vector<dlp::BigInt> logs_;    // analytic
  std::vector<SparseState> states_;  // statevector
  // Analytic on machine words (p − 1 < 2^62): the logs, 2^k, p − 1, and the indices
  // sorted by log (for candidates()).
  bool words_ = false;
  std::vector<std::uint64_t> logs64_;
  std::uint64_t length64_ = 0, order64_ = 0;
  std::vector<std::size_t> by_log_;
};

/// One estimate of an overlap q from R shots: K/R, K ~ Binomial(R, q); q when R = 0.
double estimate_kernel_entry(double q, std::uint64_t shots, Rng& rng);

/// The training Gram matrix: exact overlaps and their shot estimates.
struct GramEstimate {
  Eigen::MatrixXd exact;
  Eigen::MatrixXd estimated;
  KernelCost cost;
};

/// Estimates the Gram matrix of `states` with R shots per off-diagonal entry, the
/// seeds as in the file comment.
GramEstimate estimate_gram(const FeatureStates& states, std::uint64_t shots, std::uint64_t seed);

/// A trained implicit quantum SVM.
class QuantumKernelSvm {
 public:
  /// Prepares the N feature states, estimates and repairs the Gram matrix, runs SMO.
  /// Throws std::invalid_argument for an empty set, a bad label, a single class, and
  /// as FeatureStates, repair_psd and train_smo do.
  QuantumKernelSvm(const SimulationOracle& oracle, const std::vector<TrainingPoint>& points,
                   QuantumKernelConfig config);

  /// f(x) = Σ α_i y_i k̂(x_i, x) + b, each k̂ with fresh shots (R per support vector).
  double decision_value(const dlp::BigInt& x, Rng& rng) const;
  /// sign f(x) (+1 at f = 0).
  int predict(const dlp::BigInt& x, Rng& rng) const;
  /// sign f(x) with the exact kernel at prediction (the trained α and b kept).
  int predict_noiseless(const dlp::BigInt& x) const;

  const QuantumKernelConfig& config() const { return config_; }
  /// The repair applied and the eigenvalues before and after.
  const RepairedGram& repair() const { return repair_; }
  const SvmSolution& solution() const { return solution_; }
  /// Training cost: N evolutions, N(N−1)/2 entries, R·N(N−1)/2 shots.
  const KernelCost& training_cost() const { return training_cost_; }
  /// Cost of one prediction: 1 evolution, one entry per support vector.
  KernelCost prediction_cost() const;
  /// Training accuracy of sign f on the (repaired, estimated) Gram matrix.
  double training_accuracy() const { return training_accuracy_; }

 private:
  double decision(const dlp::BigInt& x, Rng* rng) const;

  const SimulationOracle* oracle_;  // non-owning
  QuantumKernelConfig config_;
  std::vector<dlp::BigInt> support_x_;
  std::vector<double> support_weight_;  // α_i y_i
  FeatureStates support_states_;
  RepairedGram repair_;
  SvmSolution solution_;
  KernelCost training_cost_;
  double training_accuracy_ = 0.0;
};

}  // namespace pqrl::learners::svm
