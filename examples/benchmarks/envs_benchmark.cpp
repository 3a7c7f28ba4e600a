// Steps per second of every registered environment (through make(), so with the
// TimeLimit wrapper and virtual dispatch, as a trainer sees them), and the cost of one
// evaluation of the PQC-generated tasks' labelling circuit.
//   build/examples/bench_envs --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <string>

#include "pqrl/envs/pqc_labeller.hpp"
#include "pqrl/envs/registry.hpp"

namespace {

void step_env(benchmark::State& state, const std::string& id) {
  auto env = pqrl::envs::make(id);
  env->reset(0);
  std::uint64_t t = 0;
  const int n = env->num_actions();
  for (auto _ : state) {
    // A fixed, cheap action pattern; episodes restart when they end.
    const auto r =
        env->step(static_cast<int>((t * 2654435761u >> 7) % static_cast<std::uint64_t>(n)));
    benchmark::DoNotOptimize(r.observation.data());
    if (r.done()) env->reset();
    ++t;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void labeller_probabilities(benchmark::State& state) {
  const auto labeller = pqrl::envs::PqcLabeller::from_seed(0);
  double s0 = 0.1;
  for (auto _ : state) {
    auto p = labeller.probabilities(s0, 2.0);
    benchmark::DoNotOptimize(p);
    s0 += 1e-3;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK_CAPTURE(step_env, CartPole, std::string("CartPole-v1"));
BENCHMARK_CAPTURE(step_env, MountainCar, std::string("MountainCar-v0"));
BENCHMARK_CAPTURE(step_env, Acrobot, std::string("Acrobot-v1"));
BENCHMARK_CAPTURE(step_env, SlPqc, std::string("SL-PQC"));
BENCHMARK_CAPTURE(step_env, CliffwalkPqc, std::string("Cliffwalk-PQC"));
BENCHMARK_CAPTURE(step_env, CognitiveRadio, std::string("CognitiveRadio"));
BENCHMARK(labeller_probabilities);

BENCHMARK_MAIN();
