// With the parameters the Theorem 2 calculator proposes, the trained noisy
// classifier reaches test accuracy ≥ 1 − ε in at least a 1 − δ fraction of seeds
// (Monte Carlo over seeds, one-sided 95% Wilson lower bound on the success rate).
#include <gtest/gtest.h>

#include <cmath>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/theorem2.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

double wilson_lower(int successes, int trials, double z) {
  const double p = static_cast<double>(successes) / trials;
  const double centre = (p + z * z / (2.0 * trials)) / (1 + z * z / trials);
  const double half =
      z * std::sqrt(p * (1 - p) / trials + z * z / (4.0 * trials * trials)) / (1 + z * z / trials);
  return centre - half;
}

struct Outcome {
  double test_accuracy;
  double noiseless_accuracy;
};

// One seed: fresh concept over `group`, proposed |X| samples, argmin training with
// shot noise, then `test_size` fresh noisy predictions.
Outcome run_seed(const pqrl::dlp::Group& group, const svm::ParameterSet& params, std::uint64_t seed,
                 int test_size) {
  pqrl::Rng rng(seed);
  const BigInt g = group.random_generator(rng);
  const BigInt s = pqrl::dlp::random_below(rng, group.order());
  const pqrl::dlp::Concept target(group, g, s);
  svm::SimulationOracle oracle(group, g);
  std::vector<svm::TrainingPoint> points;
  for (int i = 0; i < static_cast<int>(params.train_size); ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
    oracle.remember(sample);
    points.push_back({sample.point.x, sample.point.label});
  }
  svm::ArgminConfig config;
  config.k = params.k;
  config.noise = {svm::NoiseKind::shots, static_cast<std::uint64_t>(params.shots)};
  config.seed = pqrl::derive_seed(seed, 1);
  const auto trained = svm::train_argmin(oracle, points, config);
  const svm::QuantumSvmClassifier classifier(oracle, params.k, trained.s_prime, config.noise);
  int correct = 0;
  pqrl::Rng noise(pqrl::derive_seed(seed, 2));
  for (int i = 0; i < test_size; ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
    oracle.remember(sample);
    correct += classifier.predict(sample.point.x, noise) == sample.point.label;
  }
  const svm::QsvmGeometry geo(group.order(), params.k);
  return {static_cast<double>(correct) / test_size, geo.noiseless_accuracy(trained.s_prime, s)};
}

TEST(Theorem2Accuracy, ProposedParametersMeetTheTargetForSmallN) {
  const double eps = 0.05, delta = 0.1;
  for (long bits : {16L, 24L, 32L}) {
    pqrl::Rng prime_rng(static_cast<std::uint64_t>(bits));
    const auto prime = pqrl::dlp::random_safe_prime(bits, prime_rng);
    const pqrl::dlp::Group group(prime.p, prime.p_minus_1);
    const long n = NTL::NumBits(group.order() - 1);
    const auto params = svm::proposed({n, eps, delta});
    ASSERT_TRUE(params.valid_k);
    const int seeds = 60;
    int successes = 0;
    double worst = 1.0;
    for (int seed = 0; seed < seeds; ++seed) {
      const auto outcome =
          run_seed(group, params, 5000 * static_cast<std::uint64_t>(bits) + seed, 2000);
      successes += outcome.test_accuracy >= 1 - eps;
      worst = std::min(worst, outcome.noiseless_accuracy);
    }
    EXPECT_GE(wilson_lower(successes, seeds, 1.645), 1 - delta)
        << bits << " bits: " << successes << "/" << seeds << " seeds reached accuracy " << 1 - eps;
    RecordProperty("worst_noiseless_accuracy_" + std::to_string(bits), std::to_string(worst));
    RecordProperty("successes_" + std::to_string(bits),
                   std::to_string(successes) + "/" + std::to_string(seeds));
  }
}

}  // namespace
