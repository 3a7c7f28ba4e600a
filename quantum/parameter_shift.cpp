#include "pqrl/quantum/parameter_shift.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace pqrl::quantum {

namespace {
bool trainable(const Op& op) {
  return op.angle.source == AngleSource::parameter || op.angle.source == AngleSource::scaled_input;
}
// ∂θ_k/∂p for the parameter op k reads.
double chain_factor(const Simulator& simulator, const Op& op) {
  return op.angle.source == AngleSource::parameter
             ? 1.0
             : simulator.input()[static_cast<std::size_t>(op.angle.input)];
}
}  // namespace

double parameter_shift_gradient(Simulator& simulator, std::span<const double> diagonal,
                                std::span<double> gradient) {
  const auto& circuit = simulator.circuit();
  if (gradient.size() != static_cast<std::size_t>(circuit.num_parameters())) {
    throw std::invalid_argument(fmt::format(
        "parameter_shift_gradient: gradient of length {}, the circuit has {} parameters",
        gradient.size(), circuit.num_parameters()));
  }
  if (diagonal.size() != simulator.state().dimension()) {
    throw std::invalid_argument(
        fmt::format("parameter_shift_gradient: diagonal of length {}, expected {}", diagonal.size(),
                    simulator.state().dimension()));
  }
  std::fill(gradient.begin(), gradient.end(), 0.0);
  constexpr double shift = std::numbers::pi / 2;
  const auto& ops = circuit.ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (!trainable(ops[k])) continue;
    simulator.run_shifted(k, shift);
    const double plus = expectation_diagonal(simulator.state(), diagonal);
    simulator.run_shifted(k, -shift);
    const double minus = expectation_diagonal(simulator.state(), diagonal);
    gradient[static_cast<std::size_t>(ops[k].angle.parameter)] +=
        0.5 * (plus - minus) * chain_factor(simulator, ops[k]);
  }
  simulator.run();
  return expectation_diagonal(simulator.state(), diagonal);
}

int num_trainable_ops(const Circuit& circuit) noexcept {
  int count = 0;
  for (const auto& op : circuit.ops()) count += trainable(op) ? 1 : 0;
  return count;
}

void parameter_shift_jacobian(const Simulator& simulator, Eigen::Index num_observables,
                              const ShiftedEstimate& estimate, Eigen::MatrixXd& jacobian) {
  jacobian = Eigen::MatrixXd::Zero(num_observables, simulator.circuit().num_parameters());
  Eigen::VectorXd values(num_observables);
  constexpr double shift = std::numbers::pi / 2;
  const auto& ops = simulator.circuit().ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (!trainable(ops[k])) continue;
    const double factor = 0.5 * chain_factor(simulator, ops[k]);
    const auto p = static_cast<Eigen::Index>(ops[k].angle.parameter);
    for (const double sign : {1.0, -1.0}) {
      estimate(k, sign * shift, values);
      for (Eigen::Index a = 0; a < num_observables; ++a)
        jacobian(a, p) += sign * factor * values[a];
    }
  }
}

void shot_parameter_shift_jacobian(Simulator& simulator, ShotSampler& sampler,
                                   std::span<const DiagonalObservable> observables, int shots,
                                   Rng& rng, Eigen::MatrixXd& jacobian, Eigen::VectorXd& values) {
  if (shots < 1) {
    throw std::invalid_argument(
        fmt::format("shot_parameter_shift_jacobian: {} shots (need >= 1)", shots));
  }
  for (const auto& o : observables) {
    if (o.num_qubits() != simulator.num_qubits()) {
      throw std::invalid_argument(
          fmt::format("shot_parameter_shift_jacobian: {}-qubit observable, {}-qubit circuit",
                      o.num_qubits(), simulator.num_qubits()));
    }
  }
  const auto na = static_cast<Eigen::Index>(observables.size());
  std::vector<std::uint64_t> outcomes;
  const auto measure = [&](Eigen::VectorXd& out) {
    sampler.sample(simulator.state(), shots, rng, outcomes);
    for (Eigen::Index a = 0; a < na; ++a)
      out[a] = estimate_diagonal(outcomes, observables[static_cast<std::size_t>(a)].span());
  };
  parameter_shift_jacobian(
      simulator, na,
      [&](std::size_t op, double shift, Eigen::VectorXd& out) {
        simulator.run_shifted(op, shift);
        measure(out);
      },
      jacobian);
  simulator.run();
  values.resize(na);
  measure(values);
}

}  // namespace pqrl::quantum
