#include "pqrl/quantum/single_precision.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "pqrl/core/parallel.hpp"
#include "pqrl/quantum/kernels.hpp"

namespace pqrl::quantum {

namespace {

// The options, checked here so the messages name this simulator.
int checked_block_size(const SinglePrecisionOptions& o) {
  if (o.fusion_qubits < 2 || o.fusion_qubits > max_fusion_qubits) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: blocks of {} qubits outside [2, {}]",
                    o.fusion_qubits, max_fusion_qubits));
  }
  if (o.execution.threads < 1 || o.execution.threads > max_threads) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: threads {} outside [1, {}]", o.execution.threads,
                    max_threads));
  }
  if (o.execution.cache_qubits < 1 || o.execution.cache_qubits > 30) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: cache chunks of 2^{} amplitudes outside "
                    "[2^1, 2^30]",
                    o.execution.cache_qubits));
  }
  return o.fusion_qubits;
}

}  // namespace

SinglePrecisionSimulator::SinglePrecisionSimulator(Circuit circuit, SinglePrecisionOptions options)
    : circuit_(std::move(circuit)),
      program_(circuit_, checked_block_size(options), options.execution),
      // Zeroed here, so the pages are mapped by the constructor and not by the first run().
      state_(std::size_t{1} << circuit_.num_qubits(), std::complex<float>(0.0f, 0.0f)),
      angle_(circuit_.size(), 0.0),
      cos_(circuit_.size(), 1.0),
      sin_(circuit_.size(), 0.0),
      parameters_(static_cast<std::size_t>(circuit_.num_parameters()), 0.0),
      input_(static_cast<std::size_t>(circuit_.input_dim()), 0.0),
      parameters_bound_(circuit_.num_parameters() == 0),
      input_bound_(circuit_.input_dim() == 0) {
  const auto& ops = circuit_.ops();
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
}

void SinglePrecisionSimulator::bind_parameters(std::span<const double> parameters) {
  if (parameters.size() != parameters_.size()) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: {} parameters, the circuit has {}",
                    parameters.size(), parameters_.size()));
  }
  std::copy(parameters.begin(), parameters.end(), parameters_.begin());
  const auto& ops = circuit_.ops();
  for (const std::uint32_t k : parameter_ops_) {
    angle_[k] = parameters_[static_cast<std::size_t>(ops[k].angle.parameter)];
    kernels::half_angle_cos_sin(angle_[k], cos_[k], sin_[k]);
  }
  parameters_bound_ = true;
  if (input_bound_) bind_input(input_);
}

void SinglePrecisionSimulator::bind_input(std::span<const double> input) {
  if (input.size() != input_.size()) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: input of length {}, the circuit reads {}",
                    input.size(), input_.size()));
  }
  if (input.data() != input_.data()) std::copy(input.begin(), input.end(), input_.begin());
  input_bound_ = true;
  const auto& ops = circuit_.ops();
  for (const std::uint32_t k : scaled_ops_) {
    const Angle& a = ops[k].angle;
    angle_[k] = parameters_[static_cast<std::size_t>(a.parameter)] *
                input_[static_cast<std::size_t>(a.input)];
    kernels::half_angle_cos_sin(angle_[k], cos_[k], sin_[k]);
  }
}

void SinglePrecisionSimulator::check_bound() const {
  if (!parameters_bound_) {
    throw std::logic_error("single-precision simulator: run: parameters never bound");
  }
  if (!input_bound_) throw std::logic_error("single-precision simulator: run: input never bound");
}

void SinglePrecisionSimulator::run() {
  check_bound();
  program_.prepare_single(circuit_, cos_, sin_);
  // Its first pass writes every amplitude.
  program_.apply(circuit_, reinterpret_cast<float*>(state_.data()));
}

StateVector SinglePrecisionSimulator::state() const {
  StateVector out(num_qubits());
  copy_state(out);
  return out;
}

void SinglePrecisionSimulator::copy_state(StateVector& out) const {
  if (out.num_qubits() != num_qubits()) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: a state of {} qubits for a circuit of {}",
                    out.num_qubits(), num_qubits()));
  }
  auto a = out.span();
  for (std::size_t i = 0; i < state_.size(); ++i)
    a[i] = std::complex<double>(state_[i].real(), state_[i].imag());
}

double SinglePrecisionSimulator::expectation(const DiagonalObservable& observable) const {
  if (observable.num_qubits() != num_qubits()) {
    throw std::invalid_argument(
        fmt::format("single-precision simulator: an observable on {} qubits for a circuit of {}",
                    observable.num_qubits(), num_qubits()));
  }
  const double* m = observable.diagonal().data();
  const float* a = reinterpret_cast<const float*>(state_.data());
  double sum = 0.0;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const double re = a[2 * i], im = a[2 * i + 1];
    sum += m[i] * (re * re + im * im);
  }
  return sum;
}

double SinglePrecisionSimulator::expectation_z(std::uint64_t mask) const noexcept {
  const float* a = reinterpret_cast<const float*>(state_.data());
  double sum = 0.0;
  for (std::uint64_t i = 0; i < state_.size(); ++i) {
    const double re = a[2 * i], im = a[2 * i + 1];
    sum += z_sign(i, mask) * (re * re + im * im);
  }
  return sum;
}

double SinglePrecisionSimulator::norm_squared() const noexcept {
  const float* a = reinterpret_cast<const float*>(state_.data());
  double sum = 0.0;
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const double re = a[2 * i], im = a[2 * i + 1];
    sum += re * re + im * im;
  }
  return sum;
}

}  // namespace pqrl::quantum
