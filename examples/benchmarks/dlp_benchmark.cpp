// Benchmarks of dlp/: safe-prime generation against NTL's GenGermainPrime called
// directly, discrete logs on safe primes of 32–56 bits, and Pohlig–Hellman at 256
// bits with 2^20-smooth p − 1. Each iteration solves a fresh instance (new seed or
// new x), so the medians average over the randomness of prime search and rho.
// Run: build/examples/bench_dlp --benchmark_filter=... (see dlp/README.md).
#include <benchmark/benchmark.h>

#include <NTL/ZZ.h>

#include <cstdint>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/index_calculus.hpp"
#include "pqrl/dlp/primes.hpp"

namespace {

using pqrl::dlp::BigInt;

// Seeds run on across repetitions (static counters), so each repetition times
// different primes and the median is over distinct searches.
void BM_SafePrime(benchmark::State& state) {
  const long bits = state.range(0);
  static std::uint64_t seed = 0;
  for (auto _ : state) {
    pqrl::Rng rng(seed++);
    benchmark::DoNotOptimize(pqrl::dlp::random_safe_prime(bits, rng));
  }
}

void BM_NtlGenGermainPrime(benchmark::State& state) {
  const long bits = state.range(0);
  static long seed = 0;
  for (auto _ : state) {
    NTL::SetSeed(BigInt(seed++));
    BigInt q;
    NTL::GenGermainPrime(q, bits - 1, 80);  // p = 2q + 1 has `bits` bits
    benchmark::DoNotOptimize(q);
  }
}

// A fresh instance per iteration: a new safe prime of `bits` bits, its smallest
// generator and a planted log (set-up untimed). The seed counter runs across
// repetitions, so every repetition measures different instances.
void BM_DlogSafePrime(benchmark::State& state) {
  const long bits = state.range(0);
  static std::uint64_t instance = 0;
  for (auto _ : state) {
    state.PauseTiming();
    pqrl::Rng rng(pqrl::derive_seed(static_cast<std::uint64_t>(bits), instance++));
    const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
    const pqrl::dlp::Group group(safe.p, safe.p_minus_1);
    const BigInt g = group.smallest_generator();
    const BigInt x = group.pow(g, pqrl::dlp::random_below(rng, group.order()));
    state.ResumeTiming();
    benchmark::DoNotOptimize(
        pqrl::dlp::dlog(group, g, x, pqrl::dlp::DlogMethod::automatic, instance));
  }
}

void BM_PohligHellman256Smooth(benchmark::State& state) {
  static std::uint64_t instance = 0;
  pqrl::Rng rng(pqrl::derive_seed(256, instance++));
  const auto smooth = pqrl::dlp::random_smooth_prime(256, std::uint64_t{1} << 20, rng);
  const pqrl::dlp::Group group(smooth.p, smooth.p_minus_1);
  const BigInt g = group.smallest_generator();
  for (auto _ : state) {
    state.PauseTiming();
    const BigInt x = group.pow(g, pqrl::dlp::random_below(rng, group.order()));
    state.ResumeTiming();
    benchmark::DoNotOptimize(pqrl::dlp::dlog(group, g, x));
  }
}

// One method on a fresh safe prime per iteration (set-up untimed): rho against index
// calculus (first log, precomputation included) for the crossover rule. Args: bits,
// method (0 rho, 1 index calculus), threads.
void BM_DlogSafePrimeMethod(benchmark::State& state) {
  const long bits = state.range(0);
  const auto method =
      state.range(1) == 0 ? pqrl::dlp::DlogMethod::rho : pqrl::dlp::DlogMethod::index_calculus;
  static std::uint64_t instance = 0;
  std::uint64_t work = 0;
  for (auto _ : state) {
    state.PauseTiming();
    pqrl::Rng rng(pqrl::derive_seed(1000 + static_cast<std::uint64_t>(bits), instance++));
    const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
    const pqrl::dlp::Group group(safe.p, safe.p_minus_1);
    const BigInt g = group.smallest_generator();
    const BigInt x = group.pow(g, pqrl::dlp::random_below(rng, group.order()));
    pqrl::dlp::DlogOptions options;
    options.method = method;
    options.seed = instance;
    options.threads = static_cast<int>(state.range(2));
    state.ResumeTiming();
    const auto result = pqrl::dlp::solve_dlog(group, g, x, options);
    work += result.work;
    benchmark::DoNotOptimize(result);
  }
  state.counters["work"] =
      benchmark::Counter(static_cast<double>(work), benchmark::Counter::kAvgIterations);
}

// Each further log with one index-calculus precomputation (built untimed per repetition).
void BM_IndexCalculusFurtherLog(benchmark::State& state) {
  const long bits = state.range(0);
  static std::uint64_t instance = 0;
  pqrl::Rng rng(pqrl::derive_seed(2000 + static_cast<std::uint64_t>(bits), instance++));
  const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
  const pqrl::dlp::Group group(safe.p, safe.p_minus_1);
  const BigInt g = group.smallest_generator();
  pqrl::dlp::IndexCalculusOptions build;
  build.threads = 2;
  const auto table = pqrl::dlp::IndexCalculusTable::build(group, g, build);
  pqrl::dlp::DlogOptions options;
  options.table = &table;
  for (auto _ : state) {
    state.PauseTiming();
    const BigInt x = group.pow(g, pqrl::dlp::random_below(rng, group.order()));
    options.seed = instance++;
    state.ResumeTiming();
    benchmark::DoNotOptimize(pqrl::dlp::solve_dlog(group, g, x, options));
  }
}

// Safe primes: the prime search is random (geometric), so many searches per size.
// 2048 bits takes tens of seconds per search: five searches, run once for the README.
BENCHMARK(BM_SafePrime)->Arg(512)->Iterations(20)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NtlGenGermainPrime)
    ->Arg(512)
    ->Iterations(20)
    ->Repetitions(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SafePrime)->Arg(1024)->Iterations(3)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NtlGenGermainPrime)
    ->Arg(1024)
    ->Iterations(3)
    ->Repetitions(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SafePrime)->Arg(2048)->Iterations(1)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NtlGenGermainPrime)
    ->Arg(2048)
    ->Iterations(1)
    ->Repetitions(5)
    ->Unit(benchmark::kMillisecond);
// Discrete logs: each iteration a new safe prime and a new x.
BENCHMARK(BM_DlogSafePrime)->Arg(32)->Iterations(50)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DlogSafePrime)->Arg(40)->Iterations(20)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DlogSafePrime)->Arg(48)->Iterations(5)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DlogSafePrime)->Arg(50)->Iterations(3)->Repetitions(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DlogSafePrime)->Arg(56)->Iterations(1)->Repetitions(9)->Unit(benchmark::kMillisecond);
// Crossover rho vs index calculus (one thread each), and index calculus on two threads.
BENCHMARK(BM_DlogSafePrimeMethod)
    ->ArgsProduct({{40, 44, 48, 52, 56}, {0, 1}, {1}})
    ->Iterations(3)
    ->Repetitions(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DlogSafePrimeMethod)
    ->ArgsProduct({{64, 80, 96}, {1}, {1, 2}})
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IndexCalculusFurtherLog)
    ->Arg(64)
    ->Arg(80)
    ->Arg(96)
    ->Iterations(10)
    ->Repetitions(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PohligHellman256Smooth)->Iterations(50)->Repetitions(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
