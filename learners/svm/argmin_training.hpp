#pragma once
/// \file
/// Argmin training of the explicit quantum SVM (Appendix K): for each candidate
/// g^{s'} = x_j of the training set X, the noisy training loss
///   L̃(s') = (1/2|X|) Σ_{x∈X} |h̃_{s'}(x) − f_s(x)|  (the fraction of mistakes),
/// then g^{s'} = argmin_j L̃ (ties: the smallest j).
///
/// Randomness contract (what makes the two engines agree bit for bit and the
/// result independent of the thread count): candidate j draws from
/// Rng(derive_seed(seed, j)); within a candidate the points are visited in index
/// order and a point consumes randomness only when Pr[h̃ = +1] ∉ {0, 1}. The
/// adversarial model is told each point's training label (its law depends on it).
///
/// Speed (analytic engine): the logs are sorted once; for a candidate, the points
/// with full overlap (|I| = 2^k) and with none (|I| = 0) are two cyclic ranges of
/// the sorted logs found by binary search, whose mistakes are counted with prefix
/// sums when their decision is deterministic; only the points near the two
/// boundaries (|I| strictly between) are visited one by one. When the bulk
/// decisions are random (few shots) every pair is visited, O(1) each. Candidates
/// are split over `threads` threads.

#include <cstdint>
#include <string>
#include <vector>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/learners/svm/noise.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"

namespace pqrl::learners::svm {

/// A training point as the agent holds it: x and the label inferred from the reward.
struct TrainingPoint {
  dlp::BigInt x;
  /// +1 or −1.
  int label = 0;
};

/// Which overlap engine evaluates the pairs.
enum class OverlapEngine { analytic, statevector };
/// "analytic" or "statevector".
std::string to_string(OverlapEngine engine);
/// Inverse of to_string; throws std::invalid_argument naming the text.
OverlapEngine parse_overlap_engine(const std::string& text);

/// Hyperparameters of argmin training.
struct ArgminConfig {
  /// k of the feature states (1 ≤ k, 2^k ≤ (p−1)/2).
  long k = 1;
  NoiseModel noise{};
  OverlapEngine engine = OverlapEngine::analytic;
  std::uint64_t seed = 0;
  /// Worker threads (≥ 1); the result does not depend on it.
  int threads = 2;
  /// Keep every candidate's loss in ArgminResult::losses.
  bool keep_losses = false;
};

/// What training returns.
struct ArgminResult {
  /// Index j of the chosen candidate in the training set.
  std::size_t index = 0;
  /// g^{s'} = x_j.
  dlp::BigInt g_s_prime;
  /// s' = log_g x_j (from the oracle; the statevector engine asks it only for this).
  dlp::BigInt s_prime;
  /// L̃(s') of the chosen candidate, in [0, 1].
  double loss = 0.0;
  /// L̃ of every candidate (when keep_losses).
  std::vector<double> losses;
};

/// Trains on `points` (non-empty, labels ±1, x ∈ [1, p−1]); the analytic engine reads
/// the logs of the points from `oracle`. Throws std::invalid_argument for an empty set,
/// a bad label or a bad config (naming it), std::domain_error when the oracle does not
/// know a log.
ArgminResult train_argmin(const SimulationOracle& oracle, const std::vector<TrainingPoint>& points,
                          const ArgminConfig& config);

/// The trained noisy classifier h̃_{s'}: each call to predict() is one fresh noisy
/// evaluation (R new shots), as on the device.
class QuantumSvmClassifier {
 public:
  /// Throws as QsvmGeometry and NoisyDecision do.
  QuantumSvmClassifier(const SimulationOracle& oracle, long k, dlp::BigInt s_prime,
                       NoiseModel noise);
  /// h̃_{s'}(x) ∈ {+1, −1}; reads log_g x from the oracle. Throws std::invalid_argument
  /// for the adversarial noise model, whose law needs the true label.
  int predict(const dlp::BigInt& x, Rng& rng) const;
  /// h̃_{s'}(x) when the noise is told the true label f_s(x) (±1): the adversarial model
  /// needs it; the other models ignore it (the same law as predict(x, rng)).
  int predict(const dlp::BigInt& x, int true_label, Rng& rng) const;
  /// h_{s'}(x), the noiseless classifier.
  int predict_noiseless(const dlp::BigInt& x) const;
  const dlp::BigInt& s_prime() const { return s_prime_; }
  const NoisyDecision& decision() const { return decision_; }

 private:
  const SimulationOracle* oracle_;  // non-owning
  dlp::BigInt s_prime_;
  NoisyDecision decision_;
};

}  // namespace pqrl::learners::svm
