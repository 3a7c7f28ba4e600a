#include "pqrl/learners/svm/argmin_training.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/learners/svm/geometry.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

struct Problem {
  pqrl::dlp::Group group;
  BigInt g;
  BigInt s;
  svm::SimulationOracle oracle;
  std::vector<svm::TrainingPoint> points;
};

// A concept over a given prime and `m` labelled samples whose logs the oracle remembers.
Problem make_problem(const pqrl::dlp::Group& group, std::size_t m, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  const BigInt g = group.random_generator(rng);
  const BigInt s = pqrl::dlp::random_below(rng, group.order());
  const pqrl::dlp::Concept target(group, g, s);
  Problem problem{group, g, s, svm::SimulationOracle(group, g), {}};
  for (std::size_t i = 0; i < m; ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
    problem.oracle.remember(sample);
    problem.points.push_back({sample.point.x, sample.point.label});
  }
  return problem;
}

pqrl::dlp::Group safe_prime_group(long bits, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  auto prime = pqrl::dlp::random_safe_prime(bits, rng);
  return pqrl::dlp::Group(prime.p, prime.p_minus_1);
}

// The definition, pair by pair: candidate j draws from Rng(derive_seed(seed, j)) and
// visits the points in index order (the documented randomness contract).
std::vector<double> reference_losses(const Problem& problem, const svm::ArgminConfig& config) {
  const svm::QsvmGeometry geo(problem.group.order(), config.k);
  const svm::NoisyDecision decision(geo, config.noise);
  const std::size_t m = problem.points.size();
  std::vector<double> losses(m);
  for (std::size_t j = 0; j < m; ++j) {
    pqrl::Rng rng(pqrl::derive_seed(config.seed, j));
    const BigInt sj = problem.oracle.log(problem.points[j].x);
    int errors = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const BigInt I = geo.intersection(problem.oracle.log(problem.points[i].x), sj);
      errors += decision.decide(I, rng) != problem.points[i].label;
    }
    losses[j] = static_cast<double>(errors) / static_cast<double>(m);
  }
  return losses;
}

std::vector<svm::NoiseModel> noise_models() {
  return {{svm::NoiseKind::none, 0},
          {svm::NoiseKind::shots, 30},       // random bulk decisions: every pair visited
          {svm::NoiseKind::shots, 1000000},  // deterministic bulk: prefix sums + boundary points
          {svm::NoiseKind::bounded, 40},
          {svm::NoiseKind::bounded, 100000}};
}

TEST(ArgminTraining, FastKernelEqualsPairByPairDefinition) {
  const auto group = safe_prime_group(20, 1);
  auto problem = make_problem(group, 150, 2);
  for (const auto& noise : noise_models()) {
    svm::ArgminConfig config;
    config.k = 12;
    config.noise = noise;
    config.seed = 99;
    config.keep_losses = true;
    const auto result = svm::train_argmin(problem.oracle, problem.points, config);
    const auto expected = reference_losses(problem, config);
    ASSERT_EQ(result.losses, expected) << svm::to_string(noise.kind) << " R " << noise.shots;
    const auto best = std::min_element(expected.begin(), expected.end()) - expected.begin();
    EXPECT_EQ(result.index, static_cast<std::size_t>(best));
    EXPECT_EQ(result.loss, expected[result.index]);
    EXPECT_EQ(result.s_prime, problem.oracle.log(result.g_s_prime));
  }
}

TEST(ArgminTraining, BigIntegerPathEqualsDefinition) {
  pqrl::Rng rng(3);
  auto prime = pqrl::dlp::random_smooth_prime(90, 1 << 16, rng);
  const pqrl::dlp::Group group(prime.p, prime.p_minus_1);
  auto problem = make_problem(group, 60, 4);
  for (const auto& noise : noise_models()) {
    svm::ArgminConfig config;
    config.k = 80;
    config.noise = noise;
    config.seed = 5;
    config.keep_losses = true;
    const auto result = svm::train_argmin(problem.oracle, problem.points, config);
    ASSERT_EQ(result.losses, reference_losses(problem, config)) << svm::to_string(noise.kind);
  }
}

TEST(ArgminTraining, EnginesAgreeBitForBitAndThreadsDoNotMatter) {
  const auto group = safe_prime_group(14, 6);
  auto problem = make_problem(group, 80, 7);
  for (const auto& noise : noise_models()) {
    svm::ArgminConfig config;
    config.k = 7;
    config.noise = noise;
    config.seed = 11;
    config.keep_losses = true;
    const auto analytic = svm::train_argmin(problem.oracle, problem.points, config);
    config.engine = svm::OverlapEngine::statevector;
    const auto statevector = svm::train_argmin(problem.oracle, problem.points, config);
    config.threads = 1;
    const auto single = svm::train_argmin(problem.oracle, problem.points, config);
    EXPECT_EQ(analytic.losses, statevector.losses) << svm::to_string(noise.kind);
    EXPECT_EQ(statevector.losses, single.losses);
    EXPECT_EQ(analytic.index, statevector.index);
  }
}

TEST(ArgminTraining, NoiselessLossOfTheTrueSecretIsItsBoundaryError) {
  // With s itself among the candidates, L(s) counts the training points within the
  // boundary windows that h_s gets wrong: at most those within 2^k of a boundary.
  const auto group = safe_prime_group(24, 8);
  auto problem = make_problem(group, 400, 9);
  svm::ArgminConfig config;
  config.k = 10;
  config.keep_losses = true;
  const auto result = svm::train_argmin(problem.oracle, problem.points, config);
  const svm::QsvmGeometry geo(group.order(), config.k);
  for (std::size_t j = 0; j < problem.points.size(); ++j) {
    // Noiseless loss = fraction of points where h_{s_j} and the labels disagree.
    int errors = 0;
    const BigInt sj = problem.oracle.log(problem.points[j].x);
    for (const auto& pt : problem.points)
      errors += geo.noiseless_label(problem.oracle.log(pt.x), sj) != pt.label;
    ASSERT_EQ(result.losses[j], static_cast<double>(errors) / problem.points.size());
  }
}

double wilson(int hits, int trials, double z, double sign) {
  const double rate = static_cast<double>(hits) / trials;
  const double centre = (rate + z * z / (2.0 * trials)) / (1 + z * z / trials);
  const double half = z * std::sqrt(rate * (1 - rate) / trials + z * z / (4.0 * trials * trials)) /
                      (1 + z * z / trials);
  return centre + sign * half;
}

struct Lemma8Counts {
  int no_point_near = 0;  // no training log within ε(p−1) of s (what Lemma 8's proof bounds)
  int argmin_far = 0;     // the argmin's s' is farther than ε(p−1) from s (what Lemma 8 claims)
};

Lemma8Counts lemma8_counts(const pqrl::dlp::Group& group, std::size_t m, double eps, int seeds) {
  Lemma8Counts counts;
  for (int seed = 0; seed < seeds; ++seed) {
    auto problem = make_problem(group, m, 1000 + static_cast<std::uint64_t>(seed));
    svm::ArgminConfig config;
    config.k = 16;  // Δ ≈ 2^-15: the boundary term is negligible
    config.seed = static_cast<std::uint64_t>(seed);
    const auto result = svm::train_argmin(problem.oracle, problem.points, config);
    counts.argmin_far += svm::cyclic_distance(result.s_prime, problem.s, group.order()) > eps;
    bool near = false;
    for (const auto& pt : problem.points)
      near |= svm::cyclic_distance(problem.oracle.log(pt.x), problem.s, group.order()) <= eps;
    counts.no_point_near += !near;
  }
  return counts;
}

// Lemma 8 (ε = 0.05, δ = 0.2): |X| = ceil(log(δ/2)/log(1−2ε)) = 22. Monte Carlo over
// 400 seeds, 32-bit safe prime, noiseless. The event its proof bounds — no training
// log within ε of s — has probability exactly (1−2ε)^|X| = 0.0985 ≤ δ/2, and the
// sample rate must match it within a 99.9% Wilson interval.
TEST(ArgminTraining, Lemma8EventHasItsPredictedRate) {
  const auto group = safe_prime_group(32, 10);
  const double eps = 0.05, delta = 0.2;
  const auto m = static_cast<std::size_t>(std::ceil(std::log(delta / 2) / std::log(1 - 2 * eps)));
  ASSERT_EQ(m, 22u);
  const int seeds = 400;
  const auto counts = lemma8_counts(group, m, eps, seeds);
  const double predicted = std::pow(1 - 2 * eps, static_cast<double>(m));
  EXPECT_LE(wilson(counts.no_point_near, seeds, 3.29, -1), predicted);
  EXPECT_GE(wilson(counts.no_point_near, seeds, 3.29, +1), predicted);
  RecordProperty("no_point_near_rate",
                 std::to_string(static_cast<double>(counts.no_point_near) / seeds));
  RecordProperty("argmin_far_rate", std::to_string(static_cast<double>(counts.argmin_far) / seeds));
}

// What Lemma 8 claims of the argmin itself holds only with a larger set: the argmin
// is not the candidate closest to s (a candidate near s may still misclassify points
// near the other boundary s + (p−1)/2). With 4× Lemma 8's count the argmin's failure
// rate is significantly below δ/2 (99% upper Wilson bound).
TEST(ArgminTraining, RecoversSecretAtLemma8RateWithFourfoldSet) {
  const auto group = safe_prime_group(32, 10);
  const double eps = 0.05, delta = 0.2;
  const int seeds = 400;
  const auto counts = lemma8_counts(group, 4 * 22, eps, seeds);
  EXPECT_LE(wilson(counts.argmin_far, seeds, 2.326, +1), delta / 2)
      << counts.argmin_far << "/" << seeds;
  RecordProperty("argmin_far_rate_4x",
                 std::to_string(static_cast<double>(counts.argmin_far) / seeds));
}

// Lemma 7 on its own: with Δ small enough that n^{2c}·Δ/2 ≤ δ/4 and R ≥ 16|X|²/(Δ²δ)
// (its proof's two union bounds), the noisy argmin equals the noiseless one w.p.
// ≥ 1 − δ/2. Here |X| = 64, δ = 0.2, 32-bit safe prime, k = 15 (Δ ≈ 2^-16, so
// |X|²Δ/2 ≈ 0.04 ≤ δ/4). Monte Carlo over 200 seeds; the rate of disagreement must
// not be significantly above δ/2 (99% lower Wilson bound). With R = 20 the noise
// changes the argmin in most seeds (the check can fail).
TEST(ArgminTraining, Lemma7NoisyArgminEqualsNoiselessAtItsShotCount) {
  const auto group = safe_prime_group(32, 10);
  const double delta = 0.2;
  const std::size_t m = 64;
  const long k = 15;
  const double Delta = svm::QsvmGeometry(group.order(), k).delta();
  ASSERT_LE(static_cast<double>(m * m) * Delta / 2, delta / 4);
  const auto lemma7_shots =
      static_cast<std::uint64_t>(std::ceil(16.0 * m * m / (Delta * Delta * delta)));
  const int seeds = 200;
  int differ = 0, differ_few_shots = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    auto problem = make_problem(group, m, 7000 + static_cast<std::uint64_t>(seed));
    svm::ArgminConfig config;
    config.k = k;
    config.seed = static_cast<std::uint64_t>(seed);
    const auto noiseless = svm::train_argmin(problem.oracle, problem.points, config);
    config.noise = {svm::NoiseKind::shots, lemma7_shots};
    differ += svm::train_argmin(problem.oracle, problem.points, config).index != noiseless.index;
    config.noise = {svm::NoiseKind::shots, 20};
    differ_few_shots +=
        svm::train_argmin(problem.oracle, problem.points, config).index != noiseless.index;
  }
  EXPECT_LE(wilson(differ, seeds, 2.326, -1), delta / 2) << differ << "/" << seeds;
  EXPECT_GT(differ_few_shots, seeds / 2) << "with R = 20 the argmin should usually move";
  RecordProperty("lemma7_differ", std::to_string(differ) + "/" + std::to_string(seeds));
  RecordProperty("few_shots_differ",
                 std::to_string(differ_few_shots) + "/" + std::to_string(seeds));
}

TEST(QuantumSvmClassifier, InfiniteShotsEqualNoiselessOnEveryStateAndCandidate) {
  const pqrl::dlp::Group group{BigInt(1019)};
  const BigInt g = group.smallest_generator();
  svm::SimulationOracle oracle(group, g);
  BigInt x(1);
  for (long y = 0; y < 1018; ++y) {  // the whole log table, by walking powers of g
    oracle.remember({{x, 0}, {BigInt(y)}});
    x = x * g % 1019;
  }
  pqrl::Rng rng(21);
  for (long sp = 0; sp < 1018; sp += 37) {
    for (auto kind : {svm::NoiseKind::shots, svm::NoiseKind::bounded}) {
      const svm::QuantumSvmClassifier classifier(oracle, 6, BigInt(sp),
                                                 {kind, std::uint64_t{1} << 62});
      for (long z = 1; z < 1019; ++z) {
        ASSERT_EQ(classifier.predict(BigInt(z), rng), classifier.predict_noiseless(BigInt(z)))
            << sp << " " << z;
      }
    }
  }
}

TEST(ArgminTraining, BadInputsNameTheValue) {
  const auto group = safe_prime_group(12, 12);
  auto problem = make_problem(group, 10, 13);
  svm::ArgminConfig config;
  config.k = 3;
  EXPECT_THROW(svm::train_argmin(problem.oracle, {}, config), std::invalid_argument);
  auto bad = problem.points;
  bad[3].label = 0;
  try {
    svm::train_argmin(problem.oracle, bad, config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("label 0 of point 3"));
  }
  config.threads = 0;
  EXPECT_THROW(svm::train_argmin(problem.oracle, problem.points, config), std::invalid_argument);
  config.threads = 1;
  svm::SimulationOracle empty(group, problem.g);
  EXPECT_THROW(svm::train_argmin(empty, problem.points, config), std::domain_error);
  EXPECT_THROW(svm::parse_overlap_engine("magic"), std::invalid_argument);
}

}  // namespace

namespace {

// The definition for the adversarial model, pair by pair: the adversary is told each
// point's training label.
std::vector<double> adversarial_reference_losses(const Problem& problem,
                                                 const svm::ArgminConfig& config) {
  const svm::QsvmGeometry geo(problem.group.order(), config.k);
  const svm::NoisyDecision decision(geo, config.noise);
  const std::size_t m = problem.points.size();
  std::vector<double> losses(m);
  for (std::size_t j = 0; j < m; ++j) {
    pqrl::Rng rng(pqrl::derive_seed(config.seed, j));
    const BigInt sj = problem.oracle.log(problem.points[j].x);
    int errors = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const BigInt I = geo.intersection(problem.oracle.log(problem.points[i].x), sj);
      const int label = problem.points[i].label;
      errors += decision.decide(I, label, rng) != label;
    }
    losses[j] = static_cast<double>(errors) / static_cast<double>(m);
  }
  return losses;
}

TEST(ArgminTraining, AdversarialKernelsEqualPairByPairDefinition) {
  const auto group = safe_prime_group(14, 6);
  auto problem = make_problem(group, 80, 7);
  for (std::uint64_t R : {30ULL, 100000ULL}) {
    svm::ArgminConfig config;
    config.k = 7;
    config.noise = {svm::NoiseKind::adversarial, R};
    config.seed = 11;
    config.keep_losses = true;
    const auto expected = adversarial_reference_losses(problem, config);
    const auto analytic = svm::train_argmin(problem.oracle, problem.points, config);
    ASSERT_EQ(analytic.losses, expected) << R;
    config.engine = svm::OverlapEngine::statevector;
    config.threads = 1;
    ASSERT_EQ(svm::train_argmin(problem.oracle, problem.points, config).losses, expected) << R;
  }
  pqrl::Rng rng(3);
  auto prime = pqrl::dlp::random_smooth_prime(90, 1 << 16, rng);
  const pqrl::dlp::Group big_group(prime.p, prime.p_minus_1);
  auto big = make_problem(big_group, 40, 4);
  svm::ArgminConfig config;
  config.k = 80;
  config.noise = {svm::NoiseKind::adversarial, 40};
  config.seed = 5;
  config.keep_losses = true;
  ASSERT_EQ(svm::train_argmin(big.oracle, big.points, config).losses,
            adversarial_reference_losses(big, config));
}

TEST(ArgminTraining, AdversarialWithZeroBoundEqualsNoiseless) {
  const auto group = safe_prime_group(20, 1);
  auto problem = make_problem(group, 150, 2);
  svm::ArgminConfig config;
  config.k = 12;
  config.seed = 99;
  config.keep_losses = true;
  const auto noiseless = svm::train_argmin(problem.oracle, problem.points, config);
  config.noise = {svm::NoiseKind::adversarial, 5, 0.0};
  const auto adversarial = svm::train_argmin(problem.oracle, problem.points, config);
  EXPECT_EQ(adversarial.losses, noiseless.losses);
  EXPECT_EQ(adversarial.index, noiseless.index);
}

}  // namespace
