#pragma once
/// \file
/// One explicit quantum-SVM experiment (Appendices J–K) as a library call: a fresh DLP
/// concept from a seed (safe prime of `bits` bits, random generator g and secret s),
/// training data gathered through SL-DLP, argmin training, and a test on fresh states
/// answered once each by the noisy classifier. Defaults: the parameters Theorem 2's
/// calculator proposes for ε = 0.05, δ = 0.1. `pqrl qsvm train` prints to_json(result).
///
/// Seeds: derive_seed(seed, 0) draws the prime, 1 the concept, 2 the environment,
/// 3 the training noise, 4 the test noise.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/kernel_svm.hpp"
#include "pqrl/learners/svm/noise.hpp"
#include "pqrl/learners/svm/quantum_kernel.hpp"

namespace pqrl::learners::svm {

/// Which learner: the explicit SVM trained by argmin (Appendices J–K), or Liu et al.'s
/// implicit kernel SVM (Appendix J.1, quantum_kernel.hpp).
enum class QsvmLearner { explicit_svm, kernel };
/// "explicit" or "kernel".
std::string to_string(QsvmLearner learner);
/// Inverse of to_string; throws std::invalid_argument naming the text.
QsvmLearner parse_qsvm_learner(const std::string& text);

/// What to run.
struct QsvmRunConfig {
  /// Bits of the safe prime p (≥ 3).
  long bits = 16;
  /// Master seed (see the file comment).
  std::uint64_t seed = 0;
  /// k = floor(n − t log2 n); unset: the proposed k.
  std::optional<double> t;
  /// Training-set size |X| (≥ 1); unset: the proposed one.
  std::optional<long> train_size;
  /// Circuit evaluations R per inner product; unset: the proposed R.
  std::optional<std::uint64_t> shots;
  NoiseKind noise = NoiseKind::shots;
  OverlapEngine engine = OverlapEngine::analytic;
  /// Number of test states (≥ 1).
  long test_size = 1000;
  QsvmLearner learner = QsvmLearner::explicit_svm;
  /// Kernel learner only: the Gram matrix repair and the box constraint C of SMO. Its
  /// noise is `shots` (R per kernel entry) or `none`.
  PsdRepair repair = PsdRepair::clip;
  double c = 1.0;
};

/// What a run cost (as the state-vector engine would spend it): state preparations,
/// overlap (kernel) estimates and circuit evaluations, for training and for the test.
struct QsvmRunCost {
  KernelCost training;
  KernelCost test;
  /// Process CPU seconds of training and of the test.
  double training_cpu_seconds = 0.0, test_cpu_seconds = 0.0;
};

/// What came out (big integers as decimal strings in the JSON).
struct QsvmRunResult {
  QsvmRunConfig config;
  dlp::BigInt p, g, s, s_prime;
  long n = 0, k = 0, train_size = 0;
  /// Shots actually used (0 without noise).
  std::uint64_t shots = 0;
  /// Δ of the classifier's geometry.
  double delta = 0.0;
  /// |s' − s| / (p − 1), cyclic.
  double distance = 0.0;
  double training_loss = 0.0;
  double test_accuracy = 0.0;
  /// Accuracy of s' without noise (exact).
  double noiseless_accuracy = 0.0;
  /// Wall-clock seconds of the whole run.
  double seconds = 0.0;
  QsvmRunCost cost;
  /// Kernel learner only: the repair, the most negative eigenvalue before it, the
  /// number of support vectors and the noiseless-kernel test accuracy.
  double min_eigenvalue_before = 0.0;
  std::size_t support_vectors = 0;
};

/// Runs the experiment. Throws std::invalid_argument for bits < 3, train_size or
/// test_size < 1, no proposed k for this n without t, or a bad engine for the size.
QsvmRunResult run_qsvm(const QsvmRunConfig& config);

/// The result as one JSON object (also names the child seeds); the kernel learner's
/// adds its learner, repair, eigenvalue, support vectors and costs.
nlohmann::json to_json(const QsvmRunResult& result);

/// One row of the noise comparison: one R, one model, means over the seeds.
struct NoiseComparisonRow {
  std::uint64_t shots = 0;
  NoiseKind noise = NoiseKind::none;
  /// Means over seeds 0 … seeds−1 of training loss, noisy test accuracy (the noise
  /// applied at test time too) and the exact noiseless accuracy of the trained s'.
  double training_loss = 0.0, test_accuracy = 0.0, noiseless_accuracy = 0.0;
  /// Fewest noiseless accuracy over the seeds.
  double worst_noiseless_accuracy = 1.0;
};

/// Argmin training under the mild uniform (`bounded`), binomial `shots` and
/// `adversarial` models, side by side: for each R in `shots` and each model, run_qsvm
/// with `base` (its seed, noise and shots replaced) for seeds 0 … seeds−1 — the same
/// concepts and data for every model. Throws std::invalid_argument for seeds < 1, an
/// empty or zero R, and as run_qsvm does.
std::vector<NoiseComparisonRow> compare_noise_models(const QsvmRunConfig& base,
                                                     const std::vector<std::uint64_t>& shots,
                                                     int seeds);

/// The comparison as a fixed-width text table (one line per row, a header first).
std::string noise_comparison_table(const std::vector<NoiseComparisonRow>& rows);

/// One row of the learner comparison: means over the seeds.
struct LearnerComparisonRow {
  QsvmLearner learner = QsvmLearner::explicit_svm;
  double test_accuracy = 0.0;
  /// Explicit: the exact accuracy of s'; kernel: the noiseless-kernel accuracy on the test set.
  double noiseless_accuracy = 0.0;
  double state_evolutions = 0.0, overlap_estimates = 0.0, shots = 0.0;
  double training_cpu_seconds = 0.0, test_cpu_seconds = 0.0;
  /// Kernel only: mean and least of the most negative eigenvalue before repair.
  double min_eigenvalue_before = 0.0, worst_eigenvalue_before = 0.0;
  double support_vectors = 0.0;
};

/// The explicit and the kernel learner on the same concepts, data and test states
/// (seeds 0 … seeds−1, `base` otherwise). Throws std::invalid_argument for seeds < 1
/// and as run_qsvm does.
std::vector<LearnerComparisonRow> compare_learners(const QsvmRunConfig& base, int seeds);

/// The learner comparison as a fixed-width text table.
std::string learner_comparison_table(const std::vector<LearnerComparisonRow>& rows);

}  // namespace pqrl::learners::svm
