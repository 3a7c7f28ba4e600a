// Speed of the learners/quantum simulator on the paper's ansatz (learners/policies):
// forward + expectation and forward + full adjoint gradient, for the CartPole
// SOFTMAX-PQC preset at depth 5 and the same ansatz (circular Rzz, depth 5) on
// 2 … 24 qubits; plus the policy calls a REINFORCE trainer makes. Issue 16 adds, beside
// these (unchanged, so old and new figures compare): the fused circuits
// (BM_FusedForwardExpectation / BM_FusedAdjointGradient, args n, k, threads), the stream
// baseline at 12 and 16 qubits (BM_StreamStatePerGateAt), and 1,000 CartPole inputs in
// one batch against 1,000 single calls (BM_BatchForwardExpectation, BM_SingleForwardExpectations;
// forward + adjoint gradient: BM_BatchAdjointGradient, BM_SingleAdjointGradients), the Euler
// pass in single precision with its error against double as counters
// (BM_EulerForwardExpectationSingle), and a SOFTMAX-PQC step at 8–20 qubits op by op and
// fused (BM_PolicyGradLogProbAt).
// Peers on the same circuits: examples/benchmarks/peers/run_peers.sh.
// Run: build/examples/bench_quantum --benchmark_min_time=0.2 --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "ansatz.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/quantum/adjoint.hpp"
#include "pqrl/quantum/batch.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/parameter_shift.hpp"
#include "pqrl/quantum/simulator.hpp"
#include "pqrl/quantum/single_precision.hpp"

namespace {

using namespace pqrl::learners;
namespace quantum = pqrl::quantum;

using pqrl::benchmarks::ansatz_model;

struct Fixture {
  explicit Fixture(int qubits)
      : model(ansatz_model(qubits)),
        simulator(policies::build_circuit(model)),
        adjoint(qubits),
        observable(quantum::DiagonalObservable::z_sum(
            qubits, std::vector<quantum::ZTerm>{{1.0, qubits == 4 ? std::vector<int>{0, 1, 2, 3}
                                                                  : std::vector<int>{0, 1}}})),
        gradient(static_cast<std::size_t>(simulator.circuit().num_parameters())),
        input(static_cast<std::size_t>(qubits)) {
    pqrl::Rng rng(7);
    const Eigen::VectorXd p = policies::initial_parameters(model, rng);
    simulator.bind_parameters(std::span<const double>(p.data(), gradient.size()));
    for (int q = 0; q < qubits; ++q) input[static_cast<std::size_t>(q)] = 0.1 * (q + 1);
  }
  policies::PqcModel model;
  quantum::Simulator simulator;
  quantum::AdjointDifferentiator adjoint;
  quantum::DiagonalObservable observable;
  std::vector<double> gradient;
  std::vector<double> input;
};

// A new input every call, as in an episode: binding recomputes the encoding angles.
void next_input(std::vector<double>& input) {
  for (auto& v : input) v = v > 1.0 ? v - 1.9 : v + 0.013;
}

void BM_ForwardExpectation(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    next_input(f.input);
    f.simulator.bind_input(f.input);
    f.simulator.run();
    benchmark::DoNotOptimize(f.observable.expectation(f.simulator.state()));
  }
  state.counters["gates"] = static_cast<double>(f.simulator.circuit().size());
  state.counters["params"] = static_cast<double>(f.gradient.size());
}

void BM_ForwardAdjointGradient(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    next_input(f.input);
    f.simulator.bind_input(f.input);
    f.simulator.run();
    benchmark::DoNotOptimize(f.adjoint.gradient(f.simulator, f.observable.span(), f.gradient));
    benchmark::ClobberMemory();
  }
  state.counters["gates"] = static_cast<double>(f.simulator.circuit().size());
  state.counters["params"] = static_cast<double>(f.gradient.size());
}

// The second method, for scale: two forward passes per trainable op.
void BM_ParameterShiftGradient(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    next_input(f.input);
    f.simulator.bind_input(f.input);
    f.simulator.run();
    benchmark::DoNotOptimize(
        quantum::parameter_shift_gradient(f.simulator, f.observable.span(), f.gradient));
    benchmark::ClobberMemory();
  }
}

// Reference for the 1.5x bar: one read + write pass over the state per gate.
void BM_StreamStatePerGate(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  std::vector<double> buffer(2 * f.simulator.state().dimension(), 0.5);
  const std::size_t gates = f.simulator.circuit().size();
  for (auto _ : state) {
    for (std::size_t g = 0; g < gates; ++g) {
      double* b = buffer.data();
      for (std::size_t i = 0; i < buffer.size(); ++i) b[i] = -b[i];
      benchmark::ClobberMemory();
    }
  }
}

void BM_PolicyProbabilities(benchmark::State& state) {
  pqrl::Rng rng(3);
  auto policy = policies::make_pqc_policy(policies::preset_model("cartpole-softmax", 5), rng);
  Eigen::VectorXd s(4), probs;
  s << 0.01, -0.2, 0.03, 0.1;
  for (auto _ : state) {
    s[0] += 1e-6;
    policy->probabilities(s, probs);
    benchmark::DoNotOptimize(probs.data());
  }
}

void BM_PolicyGradLogProb(benchmark::State& state) {
  pqrl::Rng rng(3);
  auto policy = policies::make_pqc_policy(policies::preset_model("cartpole-softmax", 5), rng);
  Eigen::VectorXd s(4), g;
  s << 0.01, -0.2, 0.03, 0.1;
  for (auto _ : state) {
    s[0] += 1e-6;
    benchmark::DoNotOptimize(policy->grad_log_prob(s, 1, g));
  }
}

// The same policy with its observables ±w X0X1Z2Z3 (Appendix C.2, "pauli" terms): the
// cost of a non-diagonal observable (PauliSum values and λ = M|ψ> for the adjoint pass).
void BM_PolicyGradLogProbPauli(benchmark::State& state) {
  pqrl::Rng rng(3);
  policies::PqcModel m = policies::preset_model("cartpole-softmax", 5);
  for (auto& terms : m.observables)
    for (auto& t : terms) t.paulis = "XXZZ";
  auto policy = policies::make_pqc_policy(m, rng);
  Eigen::VectorXd s(4), g;
  s << 0.01, -0.2, 0.03, 0.1;
  for (auto _ : state) {
    s[0] += 1e-6;
    benchmark::DoNotOptimize(policy->grad_log_prob(s, 1, g));
  }
}

// ---- fused circuits (issue 16): the same circuits and observables, run as a FusionPlan
// of dense k-qubit blocks and diagonal runs; args = (qubits, k, threads).
quantum::SimulatorOptions fused_options(const benchmark::State& state, bool euler = false) {
  quantum::SimulatorOptions o;
  o.euler = euler;
  o.fusion_qubits = static_cast<int>(state.range(1));
  o.execution.threads = static_cast<int>(state.range(2));
  o.execution.thread_min_qubits = 1;  // the args choose the threads
  return o;
}

struct FusedFixture : Fixture {
  explicit FusedFixture(const benchmark::State& state, bool euler = false)
      : Fixture(static_cast<int>(state.range(0))),
        fused(simulator.circuit(), fused_options(state, euler)) {
    fused.bind_parameters(simulator.parameters());
  }
  quantum::Simulator fused;
};

void BM_FusedForwardExpectation(benchmark::State& state) {
  FusedFixture f(state);
  for (auto _ : state) {
    next_input(f.input);
    f.fused.bind_input(f.input);
    f.fused.run();
    benchmark::DoNotOptimize(f.observable.expectation(f.fused.state()));
  }
  state.counters["gates"] = static_cast<double>(f.fused.circuit().size());
  state.counters["passes"] = static_cast<double>(f.fused.fused()->plan().blocks().size());
}

void BM_FusedAdjointGradient(benchmark::State& state) {
  FusedFixture f(state);
  for (auto _ : state) {
    next_input(f.input);
    f.fused.bind_input(f.input);
    f.fused.run();
    benchmark::DoNotOptimize(f.adjoint.gradient(f.fused, f.observable.span(), f.gradient));
    benchmark::ClobberMemory();
  }
  state.counters["passes"] = static_cast<double>(f.fused.fused()->plan().blocks().size());
}

// The Euler forward pass (real Ry blocks between diagonal passes, euler_fusion.hpp) on the
// same circuits; its gradient is the Euler forward pass plus the fused backward pass.
void BM_EulerForwardExpectation(benchmark::State& state) {
  FusedFixture f(state, true);
  for (auto _ : state) {
    next_input(f.input);
    f.fused.bind_input(f.input);
    f.fused.run();
    benchmark::DoNotOptimize(f.observable.expectation(f.fused.state()));
  }
  state.counters["gates"] = static_cast<double>(f.fused.circuit().size());
  state.counters["passes"] = static_cast<double>(f.fused.euler()->passes().size());
}

void BM_EulerAdjointGradient(benchmark::State& state) {
  FusedFixture f(state, true);
  for (auto _ : state) {
    next_input(f.input);
    f.fused.bind_input(f.input);
    f.fused.run();
    benchmark::DoNotOptimize(f.adjoint.gradient(f.fused, f.observable.span(), f.gradient));
    benchmark::ClobberMemory();
  }
}

// The Euler forward pass on a single-precision state (single_precision.hpp), the same
// circuits, observable and inputs; the counters compare its first run with the double
// Euler pass on the same input: the largest amplitude error, the state's 2-norm error,
// the ⟨Z0 Z1⟩ error and the norm drift |Σ|ψ_i|² − 1|.
void BM_EulerForwardExpectationSingle(benchmark::State& state) {
  FusedFixture f(state, true);
  quantum::SinglePrecisionOptions o;
  o.fusion_qubits = static_cast<int>(state.range(1));
  o.execution = fused_options(state, true).execution;
  quantum::SinglePrecisionSimulator single(f.simulator.circuit(), o);
  single.bind_parameters(f.simulator.parameters());
  // The error on the fixture's first input (the same in every run and repetition).
  single.bind_input(f.input);
  single.run();
  f.fused.bind_input(f.input);
  f.fused.run();
  const quantum::StateVector converted = single.state();
  const Eigen::VectorXcd diff = converted.amplitudes() - f.fused.state().amplitudes();
  state.counters["max_amp_err"] = diff.cwiseAbs().maxCoeff();
  state.counters["l2_err"] = diff.norm();
  state.counters["zz_err"] =
      std::abs(single.expectation(f.observable) - f.observable.expectation(f.fused.state()));
  state.counters["norm_drift"] = std::abs(single.norm_squared() - 1.0);
  for (auto _ : state) {
    next_input(f.input);
    single.bind_input(f.input);
    single.run();
    benchmark::DoNotOptimize(single.expectation(f.observable));
  }
  state.counters["gates"] = static_cast<double>(single.circuit().size());
  state.counters["passes"] = static_cast<double>(single.program().passes().size());
}

void euler_args(benchmark::internal::Benchmark* b) {
  for (const int n : {4, 8, 12, 16, 20})
    for (const int k : {2, 3, 4}) b->Args({n, k, 1});
  for (const int n : {12, 16, 20}) b->Args({n, 2, 2});
  b->ArgNames({"n", "k", "threads"});
}

void fused_args(benchmark::internal::Benchmark* b) {
  for (const int n : {4, 8, 12, 16, 20})
    for (const int k : {2, 3, 4}) b->Args({n, k, 1});
  for (const int n : {10, 14}) b->Args({n, 2, 1});
  for (const int n : {10, 12, 14, 16, 20}) b->Args({n, 2, 2});
  b->ArgNames({"n", "k", "threads"});
}

// ---- batches: 1,000 CartPole inputs (the 4-qubit preset) in one call against 1,000
// single calls on the same inputs; the counter is the time per input.
std::vector<double> cartpole_inputs(std::size_t count) {
  std::vector<double> x(4 * count);
  pqrl::Rng rng(11);
  for (auto& v : x) v = pqrl::uniform(rng, -1.0, 1.0);
  return x;
}

void BM_BatchForwardExpectation(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  Fixture f(4);
  quantum::BatchSimulator batch(f.simulator.circuit());
  batch.bind_parameters(f.simulator.parameters());
  const auto inputs = cartpole_inputs(count);
  std::vector<double> values(count);
  for (auto _ : state) {
    batch.run(inputs, count);
    batch.expectations(f.observable.span(), values);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["per_input"] =
      benchmark::Counter(static_cast<double>(count) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SingleForwardExpectations(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  Fixture f(4);
  const auto inputs = cartpole_inputs(count);
  std::vector<double> values(count);
  for (auto _ : state) {
    for (std::size_t b = 0; b < count; ++b) {
      f.simulator.bind_input(std::span<const double>(inputs).subspan(4 * b, 4));
      f.simulator.run();
      values[b] = f.observable.expectation(f.simulator.state());
    }
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["per_input"] =
      benchmark::Counter(static_cast<double>(count) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Forward + full adjoint gradient of the same observable for every input.
void BM_BatchAdjointGradient(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  Fixture f(4);
  quantum::BatchSimulator batch(f.simulator.circuit());
  batch.bind_parameters(f.simulator.parameters());
  const auto inputs = cartpole_inputs(count);
  std::vector<double> values(count), gradients(count * f.gradient.size());
  for (auto _ : state) {
    batch.run(inputs, count);
    batch.gradients(f.observable.span(), gradients, values);
    benchmark::DoNotOptimize(gradients.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_input"] =
      benchmark::Counter(static_cast<double>(count) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SingleAdjointGradients(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  Fixture f(4);
  const auto inputs = cartpole_inputs(count);
  const std::size_t np = f.gradient.size();
  std::vector<double> values(count), gradients(count * np);
  for (auto _ : state) {
    for (std::size_t b = 0; b < count; ++b) {
      f.simulator.bind_input(std::span<const double>(inputs).subspan(4 * b, 4));
      f.simulator.run();
      values[b] = f.adjoint.gradient(f.simulator, f.observable.span(),
                                     std::span<double>(gradients).subspan(b * np, np));
    }
    benchmark::DoNotOptimize(gradients.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_input"] =
      benchmark::Counter(static_cast<double>(count) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_ForwardExpectation)
    ->Arg(4)
    ->Arg(2)
    ->Arg(6)
    ->Arg(10)
    ->Arg(16)
    ->Arg(20)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForwardAdjointGradient)
    ->Arg(4)
    ->Arg(2)
    ->Arg(6)
    ->Arg(10)
    ->Arg(16)
    ->Arg(20)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ParameterShiftGradient)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamStatePerGate)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForwardExpectation)
    ->Name("BM_ForwardExpectation24")
    ->Arg(24)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PolicyProbabilities)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PolicyGradLogProb)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PolicyGradLogProbPauli)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StreamStatePerGate)
    ->Name("BM_StreamStatePerGateAt")
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FusedForwardExpectation)->Apply(fused_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FusedAdjointGradient)->Apply(fused_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EulerForwardExpectation)->Apply(euler_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EulerAdjointGradient)->Apply(euler_args)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EulerForwardExpectationSingle)
    ->ArgsProduct({{12, 16, 20}, {2}, {1, 2}})
    ->Args({20, 3, 1})
    ->ArgNames({"n", "k", "threads"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BatchForwardExpectation)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SingleForwardExpectations)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BatchAdjointGradient)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SingleAdjointGradients)->Arg(1000)->Unit(benchmark::kMicrosecond);

// ---- a policy step at scale: SOFTMAX-PQC ∇log π (forward, softmax, adjoint pass) on the
// layered ansatz of n qubits, op by op (args n, 0) or with the fused circuit simulation
// users choose with `pqrl train --simulator fused` (args n, 1).
void BM_PolicyGradLogProbAt(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  pqrl::Rng rng(3);
  auto policy = policies::make_pqc_policy(ansatz_model(n), rng);
  auto* pqc = dynamic_cast<policies::PqcPolicy*>(policy.get());
  if (state.range(1) == 1) pqc->set_simulation(policies::CircuitSimulation::fused);
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(n, 0.1, 0.1 * n), g;
  for (auto _ : state) {
    s[0] += 1e-6;
    benchmark::DoNotOptimize(policy->grad_log_prob(s, 1, g));
  }
}
BENCHMARK(BM_PolicyGradLogProbAt)
    ->ArgsProduct({{8, 12, 16, 20}, {0, 1}})
    ->ArgNames({"n", "fused"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
