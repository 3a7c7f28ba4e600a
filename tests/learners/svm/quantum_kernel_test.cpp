#include "pqrl/learners/svm/quantum_kernel.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/primes.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

struct Problem {
  pqrl::dlp::Group group;
  BigInt g, s;
  svm::SimulationOracle oracle;
  std::vector<svm::TrainingPoint> points;
  std::vector<svm::TrainingPoint> test;
};

Problem make_problem(long bits, std::size_t m, std::size_t test, std::uint64_t seed) {
  pqrl::Rng rng(seed);
  auto prime = pqrl::dlp::random_safe_prime(bits, rng);
  pqrl::dlp::Group group(prime.p, prime.p_minus_1);
  const BigInt g = group.random_generator(rng);
  const BigInt s = pqrl::dlp::random_below(rng, group.order());
  const pqrl::dlp::Concept target(group, g, s);
  Problem p{group, g, s, svm::SimulationOracle(group, g), {}, {}};
  for (std::size_t i = 0; i < m + test; ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
    p.oracle.remember(sample);
    (i < m ? p.points : p.test).push_back({sample.point.x, sample.point.label});
  }
  return p;
}

// |⟨φ(x)|φ(y)⟩|² from dense vectors over [0, p): 2^{-k/2} at x·g^i, i < 2^k.
double dense_overlap(std::uint64_t p, std::uint64_t g, long k, std::uint64_t x, std::uint64_t y) {
  std::vector<double> a(p, 0.0), b(p, 0.0);
  const double amp = std::pow(2.0, -0.5 * static_cast<double>(k));
  std::uint64_t u = x, v = y;
  for (long i = 0; i < (1L << k); ++i) {
    a[u] += amp;
    b[v] += amp;
    u = u * g % p;
    v = v * g % p;
  }
  double dot = 0.0;
  for (std::uint64_t z = 0; z < p; ++z) dot += a[z] * b[z];
  return dot * dot;
}

TEST(QuantumKernel, BothEnginesEqualADenseReference) {
  const Problem p = make_problem(12, 40, 0, 1);
  std::vector<BigInt> xs;
  for (const auto& pt : p.points) xs.push_back(pt.x);
  const long k = 6;
  const svm::FeatureStates analytic(p.oracle, xs, k, svm::OverlapEngine::analytic);
  const svm::FeatureStates statevector(p.oracle, xs, k, svm::OverlapEngine::statevector);
  const std::uint64_t prime = pqrl::dlp::to_u64(p.group.p()), g = pqrl::dlp::to_u64(p.g);
  int nonzero = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (std::size_t j = 0; j < xs.size(); ++j) {
      const double truth =
          dense_overlap(prime, g, k, pqrl::dlp::to_u64(xs[i]), pqrl::dlp::to_u64(xs[j]));
      ASSERT_NEAR(analytic.overlap(i, j), truth, 1e-14) << i << " " << j;
      ASSERT_NEAR(statevector.overlap(i, j), truth, 1e-14) << i << " " << j;
      nonzero += truth > 0;
    }
  }
  EXPECT_GT(nonzero, 40);  // some off-diagonal entries are non-zero
}

TEST(QuantumKernel, GramFromShotsIsSeededUnbiasedAndCounted) {
  const Problem p = make_problem(12, 30, 0, 2);
  std::vector<BigInt> xs;
  for (const auto& pt : p.points) xs.push_back(pt.x);
  const svm::FeatureStates states(p.oracle, xs, 8, svm::OverlapEngine::analytic);
  const auto a = svm::estimate_gram(states, 200, 5);
  const auto b = svm::estimate_gram(states, 200, 5);
  EXPECT_EQ(a.estimated, b.estimated);
  EXPECT_EQ(a.cost.state_evolutions, 30u);
  EXPECT_EQ(a.cost.kernel_entries, 435u);
  EXPECT_EQ(a.cost.shots, 200u * 435u);
  EXPECT_EQ(a.estimated.diagonal(), Eigen::VectorXd::Ones(30));
  EXPECT_EQ(a.estimated, a.estimated.transpose());
  // Each entry is K/200 with K ~ Binomial(200, k): mean over seeds ≈ k.
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(30, 30);
  const int seeds = 400;
  for (int s = 0; s < seeds; ++s)
    mean += svm::estimate_gram(states, 200, 100 + s).estimated / seeds;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      const double q = a.exact(i, j);
      EXPECT_NEAR(mean(i, j), q, 5 * std::sqrt(q * (1 - q) / (200.0 * seeds)) + 1e-12);
    }
  }
}

TEST(QuantumKernel, LearnsTheConceptAndReportsTheRepair) {
  const Problem p = make_problem(14, 400, 300, 3);
  svm::QuantumKernelConfig config;
  config.k = 8;  // 2^k/(p−1) ≈ 1/32: about 25 training neighbours per point
  config.smo.c = 10.0;
  const svm::QuantumKernelSvm exact(p.oracle, p.points, config);
  EXPECT_GE(exact.repair().min_eigenvalue_before, -1e-10);  // the exact Gram is PSD
  config.shots = 100;
  config.seed = 4;
  const svm::QuantumKernelSvm noisy(p.oracle, p.points, config);
  EXPECT_LT(noisy.repair().min_eigenvalue_before, -1e-3);  // shots break PSD
  EXPECT_EQ(noisy.repair().repair, svm::PsdRepair::clip);
  EXPECT_GE(noisy.repair().min_eigenvalue_after, -1e-10);
  EXPECT_EQ(noisy.training_cost().state_evolutions, 400u);
  EXPECT_EQ(noisy.training_cost().kernel_entries, 400u * 399u / 2u);
  EXPECT_EQ(noisy.prediction_cost().kernel_entries, noisy.solution().support_vectors);
  pqrl::Rng rng(9);
  int right_exact = 0, right_noisy = 0;
  for (const auto& t : p.test) {
    right_exact += exact.predict_noiseless(t.x) == t.label;
    right_noisy += noisy.predict(t.x, rng) == t.label;
  }
  EXPECT_GE(right_exact, 270);  // ≥ 90% of 300
  EXPECT_GE(right_noisy, 240);
  config.repair = svm::PsdRepair::shift;
  const svm::QuantumKernelSvm shifted(p.oracle, p.points, config);
  EXPECT_EQ(shifted.repair().repair, svm::PsdRepair::shift);
  EXPECT_NEAR(shifted.repair().min_eigenvalue_after, 0.0, 1e-10);
}

}  // namespace

namespace {

TEST(QuantumKernel, CandidatesHoldEveryNonZeroOverlap) {
  const Problem p = make_problem(16, 300, 50, 6);
  std::vector<BigInt> xs, ys;
  for (const auto& pt : p.points) xs.push_back(pt.x);
  for (const auto& pt : p.test) ys.push_back(pt.x);
  for (long k : {1L, 6L, 10L}) {
    const svm::FeatureStates train(p.oracle, xs, k, svm::OverlapEngine::analytic);
    const svm::FeatureStates probe(p.oracle, ys, k, svm::OverlapEngine::analytic);
    for (std::size_t j = 0; j < ys.size(); ++j) {
      const auto c = train.candidates(probe, j);
      ASSERT_TRUE(std::is_sorted(c.begin(), c.end()));
      std::size_t next = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const bool listed = next < c.size() && c[next] == i;
        if (listed) ++next;
        if (train.overlap(i, probe, j) > 0.0) {
          ASSERT_TRUE(listed) << k << " " << i << " " << j;
        }
      }
      ASSERT_EQ(next, c.size());
    }
  }
}

}  // namespace
