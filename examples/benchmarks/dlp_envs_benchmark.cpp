// Steps per second of the DLP environments (envs/dlp/), and what a deterministic
// Cliffwalk-DLP move costs: the label of i+1 is solved by the dlp solvers
// (Pohlig–Hellman) and cached. Correct actions are taken from the environment's own
// record, so episodes never die and every step is a move.
// Run: build/examples/bench_dlp_envs
#include <benchmark/benchmark.h>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"

namespace {

using pqrl::dlp::BigInt;
namespace envs = pqrl::envs;

struct Instance {
  pqrl::dlp::Group group;
  BigInt g;
  BigInt s;
};

Instance make(long bits, bool smooth) {
  pqrl::Rng rng(static_cast<std::uint64_t>(bits) * 2 + (smooth ? 1 : 0));
  auto prime = smooth ? pqrl::dlp::random_smooth_prime(bits, 1 << 16, rng)
                      : pqrl::dlp::random_safe_prime(bits, rng);
  pqrl::dlp::Group group(prime.p, prime.p_minus_1);
  BigInt g = group.random_generator(rng);
  BigInt s = pqrl::dlp::random_below(rng, group.order());
  return {std::move(group), std::move(g), std::move(s)};
}

// The correct action from the environment's record (what only the oracle may read).
int correct_action(const envs::DlpEnv& env, const pqrl::dlp::Concept& target, const BigInt& x) {
  return envs::action_of_label(
      target.label_of_log(*envs::SimulationOracleAccess::recorded_log(env, x)));
}

void cliffwalk(benchmark::State& state, bool smooth, double delta) {
  const auto inst = make(state.range(0), smooth);
  const pqrl::dlp::Concept target(inst.group, inst.g, inst.s);
  envs::CliffwalkDlpConfig config;
  config.delta = delta;
  envs::CliffwalkDlp env(inst.group, inst.g, inst.s, config);
  auto obs = env.reset(1);
  for (auto _ : state) {
    const auto step = env.step(correct_action(env, target, obs.x));
    obs = step.observation;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["solved_logs"] = static_cast<double>(env.solved_logs());
}

void BM_CliffwalkSmoothNoSlip(benchmark::State& state) { cliffwalk(state, true, 0.0); }
void BM_CliffwalkSafeNoSlip(benchmark::State& state) { cliffwalk(state, false, 0.0); }
void BM_CliffwalkSafeDelta086(benchmark::State& state) { cliffwalk(state, false, 0.86); }
void BM_CliffwalkSafeDeltaOne(benchmark::State& state) { cliffwalk(state, false, 1.0); }
BENCHMARK(BM_CliffwalkSmoothNoSlip)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CliffwalkSafeNoSlip)->Arg(32)->Arg(40)->Arg(48)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CliffwalkSafeDelta086)->Arg(48)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CliffwalkSafeDeltaOne)->Arg(64)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_SlDlpStep(benchmark::State& state) {
  const auto inst = make(state.range(0), true);
  const pqrl::dlp::Concept target(inst.group, inst.g, inst.s);
  envs::SlDlp env(inst.group, inst.g, inst.s, {1000000000, 1.0});
  auto obs = env.reset(1);
  for (auto _ : state) {
    const auto step = env.step(correct_action(env, target, obs.x));
    obs = step.observation;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SlDlpStep)->Arg(64)->Arg(2048)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
