// Qulacs on the bench_quantum layered circuit: gate by gate, with the light optimiser and
// with the block optimiser (max block 2 and 3), re-optimised for every new input as a
// user binding new encoding angles must. Built only by run_peers.sh from QULACS_SRC.
#include <benchmark/benchmark.h>
#include <cppsim/circuit.hpp>
#include <cppsim/circuit_optimizer.hpp>
#include <cppsim/gate_factory.hpp>
#include <cppsim/state.hpp>

#include "circuits.hpp"

namespace {

// Qulacs rotations are exp(+iθP/2): negate the angles. Qulacs' qubit 0 is the least
// significant bit of an index, pqrl's the most: qubit q here is n − 1 − q there, so both
// apply every gate to the same bit positions.
QuantumCircuit* build(int n, double shift) {
  auto* c = new QuantumCircuit(static_cast<UINT>(n));
  const auto bit = [n](int q) { return static_cast<UINT>(n - 1 - q); };
  for (const auto& g : peers::layered(n, shift)) {
    if (g.name == "h") c->add_H_gate(bit(g.q0));
    if (g.name == "ry") c->add_RY_gate(bit(g.q0), -g.angle);
    if (g.name == "rz") c->add_RZ_gate(bit(g.q0), -g.angle);
    if (g.name == "rzz") c->add_gate(gate::PauliRotation({bit(g.q0), bit(g.q1)}, {3, 3}, -g.angle));
  }
  return c;
}

// mode 0: gate by gate, the circuit built once (the gate application alone: a new input
// needs new gates, which this mode does not time, so it flatters Qulacs); 1: rebuilt and
// optimize_light per call; 2, 3: rebuilt and optimize(circuit, 2 | 3) per call, as a
// user binding a new input must (merged matrices depend on the angles); 12, 13:
// optimize(circuit, 2 | 3) once, application alone (Qulacs' best case).
void BM_QulacsForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  QuantumState psi(static_cast<UINT>(n));
  double shift = 0.0;
  QuantumCircuit* once = nullptr;
  if (mode == 0 || mode >= 12) {
    once = build(n, shift);
    QuantumCircuitOptimizer opt;
    if (mode >= 12) opt.optimize(once, static_cast<UINT>(mode - 10));
  }
  for (auto _ : state) {
    shift += 0.013;
    QuantumCircuit* c = once;
    if (c == nullptr) {
      c = build(n, shift);
      QuantumCircuitOptimizer opt;
      if (mode == 1) opt.optimize_light(c);
      if (mode >= 2) opt.optimize(c, static_cast<UINT>(mode));
    }
    psi.set_zero_state();
    c->update_quantum_state(&psi);
    benchmark::DoNotOptimize(psi.data_c());
    state.counters["passes"] = static_cast<double>(c->gate_list.size());
    if (c != once) delete c;
  }
  delete once;
}

BENCHMARK(BM_QulacsForward)
    ->ArgsProduct({{4, 12, 16, 20}, {0, 1, 2, 3, 12, 13}})
    ->ArgNames({"n", "mode"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
