// Benchmarks of the explicit quantum SVM (learners/svm/):
//  - argmin training time against |X| = 256 … 16,384 (32-bit safe prime, both
//    cores), with the least-squares growth exponent of time ∝ |X|^a printed at
//    the end, for the proposed shot count (deterministic bulk decisions: sorted
//    logs + prefix sums) and for R = 30 shots (every pair drawn: |X|² work);
//  - overlap evaluations per second for the analytic engine (32 and 256 bits) and
//    for the state-vector engine (n = 16).
// Run: build/examples/bench_svm
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/geometry.hpp"
#include "pqrl/learners/svm/state_vector_engine.hpp"
#include "pqrl/learners/svm/theorem2.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace svm = pqrl::learners::svm;

pqrl::dlp::Group safe_group(long bits) {
  pqrl::Rng rng(static_cast<std::uint64_t>(bits));
  auto prime = pqrl::dlp::random_safe_prime(bits, rng);
  return pqrl::dlp::Group(prime.p, prime.p_minus_1);
}

void argmin(benchmark::State& state, std::uint64_t shots) {
  const auto group = safe_group(32);
  pqrl::Rng rng(1);
  const BigInt g = group.random_generator(rng);
  const pqrl::dlp::Concept target(group, g, pqrl::dlp::random_below(rng, group.order()));
  svm::SimulationOracle oracle(group, g);
  std::vector<svm::TrainingPoint> points;
  for (long i = 0; i < state.range(0); ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(target, rng);
    oracle.remember(sample);
    points.push_back({sample.point.x, sample.point.label});
  }
  const auto params = svm::proposed({32, 0.05, 0.1});
  svm::ArgminConfig config;
  config.k = params.k;
  config.noise = {svm::NoiseKind::shots,
                  shots == 0 ? static_cast<std::uint64_t>(params.shots) : shots};
  config.threads = 2;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    config.seed = seed++;
    benchmark::DoNotOptimize(svm::train_argmin(oracle, points, config));
  }
  state.SetComplexityN(state.range(0));
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(state.range(0)) * static_cast<double>(state.range(0)),
                         benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ArgminProposedShots(benchmark::State& state) { argmin(state, 0); }
void BM_Argmin30Shots(benchmark::State& state) { argmin(state, 30); }
BENCHMARK(BM_ArgminProposedShots)
    ->RangeMultiplier(2)
    ->Range(256, 16384)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Argmin30Shots)
    ->RangeMultiplier(2)
    ->Range(256, 16384)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OverlapAnalytic(benchmark::State& state) {
  const long bits = state.range(0);
  pqrl::Rng rng(2);
  const BigInt N =
      bits == 32 ? safe_group(32).order() : pqrl::dlp::random_bits_exact(rng, bits) * 2;
  const svm::QsvmGeometry geometry(N, svm::bits_of_order(N) - 8);
  std::vector<BigInt> logs;
  for (int i = 0; i < 1024; ++i) logs.push_back(pqrl::dlp::random_below(rng, N));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(geometry.overlap(logs[i % 1024], logs[(i * 7 + 3) % 1024]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapAnalytic)->Arg(32)->Arg(256);

void BM_OverlapAnalyticWord(benchmark::State& state) {
  // The machine-word kernel the trainer runs for p − 1 < 2^62.
  pqrl::Rng rng(3);
  const std::uint64_t N = (std::uint64_t{1} << 40) - 88;
  std::vector<std::uint64_t> logs;
  for (int i = 0; i < 1024; ++i) logs.push_back(pqrl::uniform_below(rng, N));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(svm::cyclic_intersection(logs[i % 1024], std::uint64_t{1} << 30,
                                                      logs[(i * 7 + 3) % 1024], N / 2, N));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapAnalyticWord);

void BM_OverlapStateVector(benchmark::State& state) {
  // n = 16, k = 8: 256 and (p−1)/2 ≈ 2^15 nonzero amplitudes per evaluation.
  const auto group = safe_group(16);
  const BigInt g = group.smallest_generator();
  const svm::StateVectorEngine engine(group.p(), g, 8);
  pqrl::Rng rng(4);
  std::vector<BigInt> xs;
  for (int i = 0; i < 64; ++i) xs.push_back(pqrl::dlp::random_below(rng, group.p() - 1) + 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(engine.overlap(xs[i % 64], xs[(i * 7 + 3) % 64]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapStateVector)->Unit(benchmark::kMicrosecond);

void BM_OverlapStateVectorBitmap(benchmark::State& state) {
  // What training does with the state-vector engine: the support of |φ_{s'}⟩ as a
  // bitmap built once per candidate, then 2^k look-ups per feature state.
  const auto group = safe_group(16);
  const BigInt g = group.smallest_generator();
  const svm::StateVectorEngine engine(group.p(), g, 8);
  const auto support = engine.variational_support(12345 % pqrl::dlp::to_u64(group.p()));
  pqrl::Rng rng(5);
  std::vector<std::uint64_t> xs;
  for (int i = 0; i < 64; ++i)
    xs.push_back(1 + pqrl::uniform_below(rng, pqrl::dlp::to_u64(group.p()) - 1));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(engine.common_support(xs[i % 64], support));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapStateVectorBitmap);

// Console output plus, per argmin family, the least-squares slope of log time on log |X|.
class ExponentReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.complexity_n <= 0) continue;
      const std::string name = run.benchmark_name();
      const std::string family = name.substr(0, name.find('/'));
      const double x = std::log(static_cast<double>(run.complexity_n));
      real_[family].push_back({x, std::log(run.GetAdjustedRealTime())});
      cpu_[family].push_back({x, std::log(run.GetAdjustedCPUTime())});
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const auto& [family, pts] : real_) {
      std::printf(
          "%s: real time ~ |X|^%.3f, main-thread CPU time ~ |X|^%.3f (least squares over %zu "
          "sizes)\n",
          family.c_str(), slope(pts), slope(cpu_[family]), pts.size());
    }
  }

 private:
  using Points = std::vector<std::pair<double, double>>;
  static double slope(const Points& pts) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : pts) {
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double n = static_cast<double>(pts.size());
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  std::map<std::string, Points> real_;
  std::map<std::string, Points> cpu_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  ExponentReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
