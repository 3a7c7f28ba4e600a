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
#include "pqrl/learners/svm/noise.hpp"

namespace pqrl::learners::svm {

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
};

/// Runs the experiment. Throws std::invalid_argument for bits < 3, train_size or
/// test_size < 1, no proposed k for this n without t, or a bad engine for the size.
QsvmRunResult run_qsvm(const QsvmRunConfig& config);

/// The result as one JSON object (also names the child seeds).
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

}  // namespace pqrl::learners::svm
