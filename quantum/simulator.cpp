#include "pqrl/quantum/simulator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "pqrl/quantum/kernels.hpp"

namespace pqrl::quantum {

Simulator::Simulator(Circuit circuit)
    : circuit_(std::move(circuit)),
      state_(circuit_.num_qubits()),
      angle_(circuit_.size(), 0.0),
      cos_(circuit_.size(), 1.0),
      sin_(circuit_.size(), 0.0),
      parameters_(static_cast<std::size_t>(circuit_.num_parameters()), 0.0),
      input_(static_cast<std::size_t>(circuit_.input_dim()), 0.0),
      parameters_bound_(circuit_.num_parameters() == 0),
      input_bound_(circuit_.input_dim() == 0) {
  const auto& ops = circuit_.ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const bool fusable = k + 1 < ops.size() && ops[k].gate == Gate::ry &&
                         ops[k + 1].gate == Gate::rz && ops[k].qubit0 == ops[k + 1].qubit0;
    steps_.push_back({static_cast<std::uint32_t>(k), fusable});
    if (fusable) ++k;
  }
  for (std::size_t k = 0; k < ops.size(); ++k) {
    switch (ops[k].angle.source) {
      case AngleSource::none:
        break;
      case AngleSource::constant:
        angle_[k] = ops[k].angle.constant;
        cos_[k] = std::cos(0.5 * angle_[k]);
        sin_[k] = std::sin(0.5 * angle_[k]);
        break;
      case AngleSource::parameter:
        parameter_ops_.push_back(static_cast<std::uint32_t>(k));
        break;
      case AngleSource::scaled_input:
        scaled_ops_.push_back(static_cast<std::uint32_t>(k));
        break;
    }
  }
  // Written once, so its pages are mapped here and not by the first run() (a zeroed
  // allocation may be mapped lazily on first write).
  state_.set_zero_state();
}

Simulator::Simulator(Circuit circuit, SimulatorOptions options) : Simulator(std::move(circuit)) {
  if (options.fusion_qubits != 0) {
    if (options.fusion_qubits < 2 || options.fusion_qubits > max_fusion_qubits) {
      throw std::invalid_argument(
          fmt::format("simulator: fusion into blocks of {} qubits outside [2, {}]",
                      options.fusion_qubits, max_fusion_qubits));
    }
    fused_.emplace(circuit_, options.fusion_qubits, options.execution);
    if (options.euler) euler_.emplace(circuit_, options.fusion_qubits, options.execution);
  } else if (options.euler) {
    throw std::invalid_argument(
        fmt::format("simulator: the Euler forward pass needs fusion into blocks of [2, {}] "
                    "qubits, got {}",
                    max_fusion_qubits, options.fusion_qubits));
  }
}

SimulatorOptions fastest_options(int num_qubits, int threads) {
  if (num_qubits < 1 || num_qubits > max_qubits) {
    throw std::invalid_argument(
        fmt::format("simulator options: {} qubits outside [1, {}]", num_qubits, max_qubits));
  }
  if (threads < 1)
    throw std::invalid_argument(fmt::format("simulator options: {} threads (need >= 1)", threads));
  SimulatorOptions options;
  if (num_qubits < euler_min_qubits) return options;
  options.fusion_qubits = 2;
  options.euler = true;
  options.execution.threads = threads;
  return options;
}

const FusedProgram* Simulator::fused() const noexcept {
  if (!fused_) return nullptr;
  if (fused_stale_) {
    fused_->prepare(circuit_, cos_, sin_);
    fused_stale_ = false;
  }
  return &*fused_;
}

void Simulator::bind_parameters(std::span<const double> parameters) {
  if (parameters.size() != parameters_.size()) {
    throw std::invalid_argument(fmt::format("simulator: {} parameters, the circuit has {}",
                                            parameters.size(), parameters_.size()));
  }
  std::copy(parameters.begin(), parameters.end(), parameters_.begin());
  const auto& ops = circuit_.ops();
  for (const std::uint32_t k : parameter_ops_) {
    const double theta = parameters_[static_cast<std::size_t>(ops[k].angle.parameter)];
    angle_[k] = theta;
    kernels::half_angle_cos_sin(theta, cos_[k], sin_[k]);
  }
  parameters_bound_ = true;
  if (input_bound_) bind_input(input_);
}

void Simulator::bind_input(std::span<const double> input) {
  if (input.size() != input_.size()) {
    throw std::invalid_argument(fmt::format("simulator: input of length {}, the circuit reads {}",
                                            input.size(), input_.size()));
  }
  if (input.data() != input_.data()) std::copy(input.begin(), input.end(), input_.begin());
  input_bound_ = true;
  const auto& ops = circuit_.ops();
  for (const std::uint32_t k : scaled_ops_) {
    const Angle& a = ops[k].angle;
    const double theta = parameters_[static_cast<std::size_t>(a.parameter)] *
                         input_[static_cast<std::size_t>(a.input)];
    angle_[k] = theta;
    kernels::half_angle_cos_sin(theta, cos_[k], sin_[k]);
  }
}

void Simulator::check_bound(const char* where) const {
  if (!parameters_bound_) {
    throw std::logic_error(fmt::format("simulator: {}: parameters never bound", where));
  }
  if (!input_bound_) {
    throw std::logic_error(fmt::format("simulator: {}: input never bound", where));
  }
}

void Simulator::apply_op(std::size_t k, double* a, bool inverse) const noexcept {
  const Op& op = circuit_.ops()[k];
  const int n = circuit_.num_qubits();
  const std::uint64_t dim = std::uint64_t{1} << n;
  const unsigned b0 = bit_of(n, op.qubit0);
  const double c = cos_[k];
  const double s = inverse ? -sin_[k] : sin_[k];
  const unsigned b1 = is_two_qubit(op.gate) ? bit_of(n, op.qubit1) : 0u;
  kernels::apply_gate(a, dim, op.gate, b0, b1, c, s);
}

void Simulator::run_steps() {
  if (euler_) {  // its first pass writes every amplitude
    euler_->prepare(circuit_, cos_, sin_);
    euler_->apply(circuit_, state_.real_data());
    fused_stale_ = true;
    return;
  }
  state_.set_zero_state();
  if (fused_) {
    fused_->prepare(circuit_, cos_, sin_);
    fused_->apply(state_.real_data());
    return;
  }
  double* a = state_.real_data();
  const int n = circuit_.num_qubits();
  const std::uint64_t dim = std::uint64_t{1} << n;
  const auto& ops = circuit_.ops();
  for (const Step& step : steps_) {
    const std::size_t k = step.op;
    if (step.fused) {
      kernels::ry_rz(a, dim, bit_of(n, ops[k].qubit0), cos_[k], sin_[k], cos_[k + 1], sin_[k + 1]);
    } else {
      apply_op(k, a, false);
    }
  }
}

void Simulator::run() {
  check_bound("run");
  run_steps();
}

void Simulator::run_shifted(std::size_t op, double shift) {
  check_bound("run_shifted");
  if (op >= circuit_.size()) {
    throw std::out_of_range(fmt::format("simulator: op {} outside [0, {})", op, circuit_.size()));
  }
  if (!is_rotation(circuit_.ops()[op].gate)) {
    throw std::invalid_argument(
        fmt::format("simulator: op {} ('{}') is not a rotation", op, describe(circuit_.ops()[op])));
  }
  // Swap in the shifted sin/cos for one run, then restore the bound ones.
  const double c = cos_[op], s = sin_[op];
  kernels::half_angle_cos_sin(angle_[op] + shift, cos_[op], sin_[op]);
  run_steps();
  cos_[op] = c;
  sin_[op] = s;
}

}  // namespace pqrl::quantum
