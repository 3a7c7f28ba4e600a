// PennyLane-Lightning (lightning.qubit C++ core) on the bench_quantum layered circuit.
// Lightning does not fuse gates: the forward pass applies them one by one. Built only by
// run_peers.sh from LIGHTNING_SRC.
//
// BM_LightningForward: reset, apply every gate, ⟨Z…Z⟩ by Lightning's own Measurements
// (the observable of bench_quantum's Fixture: Z on qubits 0–3 at 4 qubits, Z0 Z1 above).
// BM_LightningAdjointGradient: the same forward pass and then Lightning's adjoint
// Jacobian of that observable with respect to every gate angle (one observable: its
// adjointJacobianSingleObservable path, two state copies, as pqrl's adjoint pass).
// Lightning's wire 0 is the most significant bit of an index and R_P(θ) = exp(−iθP/2),
// both as in pqrl, so the gate lists are replayed as they are.
#include <benchmark/benchmark.h>

#include <AdjointJacobianLQubit.hpp>
#include <JacobianData.hpp>
#include <MeasurementsLQubit.hpp>
#include <ObservablesLQubit.hpp>
#include <StateVectorLQubitManaged.hpp>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "circuits.hpp"

namespace {

using StateVector = Pennylane::LightningQubit::StateVectorLQubitManaged<double>;
using Pennylane::Algorithms::JacobianData;
using Pennylane::Algorithms::OpsData;
using Pennylane::LightningQubit::Algorithms::AdjointJacobian;
using Pennylane::LightningQubit::Measures::Measurements;
using Pennylane::LightningQubit::Observables::NamedObs;
using Pennylane::LightningQubit::Observables::TensorProdObs;
using Pennylane::Observables::Observable;

std::shared_ptr<Observable<StateVector>> z_string(int n) {
  std::vector<std::shared_ptr<Observable<StateVector>>> factors;
  for (int q = 0; q < (n == 4 ? 4 : 2); ++q)
    factors.push_back(std::make_shared<NamedObs<StateVector>>(
        "PauliZ", std::vector<std::size_t>{static_cast<std::size_t>(q)}));
  return TensorProdObs<StateVector>::create(factors);
}

std::string lightning_name(const std::string& name) {
  if (name == "h") return "Hadamard";
  if (name == "ry") return "RY";
  if (name == "rz") return "RZ";
  return "IsingZZ";
}

void BM_LightningForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  StateVector sv(static_cast<std::size_t>(n));
  const auto observable = z_string(n);
  double shift = 0.0;
  for (auto _ : state) {
    shift += 0.013;
    sv.resetStateVector();
    for (const auto& g : peers::layered(n, shift)) {
      std::vector<std::size_t> wires{static_cast<std::size_t>(g.q0)};
      if (g.q1 >= 0) wires.push_back(static_cast<std::size_t>(g.q1));
      if (g.name == "h")
        sv.applyOperation(lightning_name(g.name), wires, false);
      else
        sv.applyOperation(lightning_name(g.name), wires, false, {g.angle});
    }
    Measurements<StateVector> measure(sv);
    benchmark::DoNotOptimize(measure.expval(*observable));
  }
  state.counters["gates"] = static_cast<double>(peers::layered(n, 0.0).size());
}

// The tape is built once, outside the timed loop (Lightning's best case: a user binding a
// new input would rebuild it; its gate costs do not depend on the angle values). Each
// call copies |0…0⟩, applies the gates and runs the backward pass.
void BM_LightningAdjointGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto observable = z_string(n);
  std::vector<std::string> names;
  std::vector<std::vector<double>> angles;
  std::vector<std::vector<std::size_t>> wires;
  for (const auto& g : peers::layered(n, 0.013)) {
    names.push_back(lightning_name(g.name));
    angles.push_back(g.name == "h" ? std::vector<double>{} : std::vector<double>{g.angle});
    wires.push_back({static_cast<std::size_t>(g.q0)});
    if (g.q1 >= 0) wires.back().push_back(static_cast<std::size_t>(g.q1));
  }
  const std::size_t num_angles = names.size() - static_cast<std::size_t>(n);  // all but the H gates
  std::vector<std::size_t> trainable(num_angles);
  std::iota(trainable.begin(), trainable.end(), std::size_t{0});
  // The four-argument constructor: the five-argument one sizes its control lists from a
  // moved-from name list in this Lightning version (empty lists, a crash in the backward pass).
  const OpsData<StateVector> ops(names, angles, wires, std::vector<bool>(names.size(), false));
  StateVector psi(static_cast<std::size_t>(n));
  psi.resetStateVector();
  const JacobianData<StateVector> tape{num_angles, psi.getLength(), psi.getData(), {observable},
                                       ops,        trainable};
  std::vector<double> jacobian(num_angles, 0.0);
  AdjointJacobian<StateVector> adjoint;
  for (auto _ : state) {
    adjoint.adjointJacobian(std::span{jacobian}, tape, psi, true);
    benchmark::DoNotOptimize(jacobian.data());
  }
  state.counters["params"] = static_cast<double>(num_angles);
}

BENCHMARK(BM_LightningForward)->Arg(4)->Arg(12)->Arg(16)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LightningAdjointGradient)
    ->Arg(4)
    ->Arg(12)
    ->Arg(16)
    ->Arg(20)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
