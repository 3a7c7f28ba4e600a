// PennyLane-Lightning (lightning.qubit C++ core) on the bench_quantum layered circuit,
// gate by gate (Lightning does not fuse). Built only by run_peers.sh from LIGHTNING_SRC.
#include <benchmark/benchmark.h>

#include <StateVectorLQubitManaged.hpp>

#include "circuits.hpp"

namespace {

using Pennylane::LightningQubit::StateVectorLQubitManaged;

void BM_LightningForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  StateVectorLQubitManaged<double> sv(static_cast<std::size_t>(n));
  double shift = 0.0;
  for (auto _ : state) {
    shift += 0.013;
    sv.resetStateVector();
    for (const auto& g : peers::layered(n, shift)) {
      const auto q0 = static_cast<std::size_t>(g.q0);
      if (g.name == "h") sv.applyOperation("Hadamard", {q0}, false);
      if (g.name == "ry") sv.applyOperation("RY", {q0}, false, {g.angle});
      if (g.name == "rz") sv.applyOperation("RZ", {q0}, false, {g.angle});
      if (g.name == "rzz")
        sv.applyOperation("IsingZZ", {q0, static_cast<std::size_t>(g.q1)}, false, {g.angle});
    }
    benchmark::DoNotOptimize(sv.getData());
  }
}

BENCHMARK(BM_LightningForward)->Arg(4)->Arg(12)->Arg(16)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
