#include "pqrl/quantum/batch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pqrl::quantum {

namespace {

constexpr std::size_t w = BatchSimulator::lanes;

// The same kernels twice: the baseline target and, where the compiler and processor
// have it, AVX2 (no FMA: lane-wise IEEE arithmetic, so both give the same bits).
#define PQRL_BATCH_VECTOR_BYTES 16
namespace portable {
#include "batch_kernels.ipp"
}  // namespace portable
#undef PQRL_BATCH_VECTOR_BYTES
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC target("avx2")
#define PQRL_BATCH_VECTOR_BYTES 32
namespace avx2 {
#include "batch_kernels.ipp"
}  // namespace avx2
#undef PQRL_BATCH_VECTOR_BYTES
#pragma GCC pop_options
#define PQRL_BATCH_AVX2 1
#endif

#ifdef PQRL_BATCH_AVX2
bool use_avx2() noexcept { return __builtin_cpu_supports("avx2"); }
#endif

}  // namespace

BatchSimulator::BatchSimulator(Circuit circuit)
    : circuit_(std::move(circuit)),
      dim_(std::uint64_t{1} << circuit_.num_qubits()),
      cos_(circuit_.size(), 1.0),
      sin_(circuit_.size(), 0.0),
      lane_cos_(circuit_.size() * w, 1.0),
      lane_sin_(circuit_.size() * w, 0.0),
      parameters_(static_cast<std::size_t>(circuit_.num_parameters()), 0.0),
      parameters_bound_(circuit_.num_parameters() == 0) {
  if (circuit_.num_qubits() > max_batch_qubits) {
    throw std::invalid_argument(fmt::format("batch simulator: {} qubits, at most {}",
                                            circuit_.num_qubits(), max_batch_qubits));
  }
  for (std::size_t k = 0; k < circuit_.size(); ++k) {
    const Angle& a = circuit_.ops()[k].angle;
    if (a.source == AngleSource::constant) {
      cos_[k] = std::cos(0.5 * a.constant);
      sin_[k] = std::sin(0.5 * a.constant);
    }
  }
}

void BatchSimulator::bind_parameters(std::span<const double> parameters) {
  if (parameters.size() != parameters_.size()) {
    throw std::invalid_argument(fmt::format("batch simulator: {} parameters, the circuit has {}",
                                            parameters.size(), parameters_.size()));
  }
  std::copy(parameters.begin(), parameters.end(), parameters_.begin());
  for (std::size_t k = 0; k < circuit_.size(); ++k) {
    const Angle& a = circuit_.ops()[k].angle;
    if (a.source == AngleSource::parameter) {
      // As Simulator binds: cos and sin of θ/2 from the same half angle.
      const double half = 0.5 * parameters_[static_cast<std::size_t>(a.parameter)];
      cos_[k] = std::cos(half);
      sin_[k] = std::sin(half);
    }
  }
  parameters_bound_ = true;
}

void BatchSimulator::run(std::span<const double> inputs, std::size_t batch) {
  const auto d = static_cast<std::size_t>(circuit_.input_dim());
  if (inputs.size() != batch * d) {
    throw std::invalid_argument(fmt::format(
        "batch simulator: {} input values for {} inputs of length {}", inputs.size(), batch, d));
  }
  if (!parameters_bound_) throw std::logic_error("batch simulator: run: parameters never bound");
  batch_ = batch;
  const std::size_t blocks = (batch + w - 1) / w;
  if (re_.size() < blocks * dim_ * w) {
    re_.resize(blocks * dim_ * w);
    im_.resize(blocks * dim_ * w);
  }
  inputs_.assign(inputs.begin(), inputs.end());
  for (std::size_t block = 0; block < blocks; ++block) run_block(block);
}

void BatchSimulator::run_block(std::size_t block) {
  const int n = circuit_.num_qubits();
  const auto& ops = circuit_.ops();
  const auto d = static_cast<std::size_t>(circuit_.input_dim());
  // Per-lane cos/sin: the encoding angles from each lane's input, the others repeated.
  for (std::size_t k = 0; k < ops.size(); ++k) {
    double* c = lane_cos_.data() + k * w;
    double* s = lane_sin_.data() + k * w;
    const Angle& a = ops[k].angle;
    if (a.source != AngleSource::scaled_input) {
      std::fill(c, c + w, cos_[k]);
      std::fill(s, s + w, sin_[k]);
      continue;
    }
    const double p = parameters_[static_cast<std::size_t>(a.parameter)];
    for (std::size_t l = 0; l < w; ++l) {
      const std::size_t b = block * w + l;
      const double x = b < batch_ ? inputs_[b * d + static_cast<std::size_t>(a.input)] : 0.0;
      const double half = 0.5 * (p * x);
      c[l] = std::cos(half);
      s[l] = std::sin(half);
    }
  }
  double* re = re_.data() + block * dim_ * w;
  double* im = im_.data() + block * dim_ * w;
  std::fill(re, re + dim_ * w, 0.0);
  std::fill(im, im + dim_ * w, 0.0);
  std::fill(re, re + w, 1.0);
#ifdef PQRL_BATCH_AVX2
  if (use_avx2()) {
    avx2::apply_all(ops, n, dim_, re, im, lane_cos_.data(), lane_sin_.data());
    return;
  }
#endif
  portable::apply_all(ops, n, dim_, re, im, lane_cos_.data(), lane_sin_.data());
}

void BatchSimulator::state(std::size_t b, StateVector& out) const {
  if (b >= batch_) {
    throw std::out_of_range(fmt::format("batch simulator: state {} outside [0, {})", b, batch_));
  }
  if (out.num_qubits() != circuit_.num_qubits()) {
    throw std::invalid_argument(
        fmt::format("batch simulator: {}-qubit output state, circuit has {}", out.num_qubits(),
                    circuit_.num_qubits()));
  }
  auto amps = out.span();
  for (std::uint64_t i = 0; i < dim_; ++i) amps[i] = amplitude(b, i);
}

void BatchSimulator::expectations(std::span<const double> diagonal, std::span<double> out) const {
  if (diagonal.size() != dim_ || out.size() != batch_) {
    throw std::invalid_argument(
        fmt::format("batch simulator: diagonal of length {} (expected {}), output of length {} "
                    "(expected {})",
                    diagonal.size(), dim_, out.size(), batch_));
  }
  for (std::size_t block = 0; block * w < batch_; ++block) {
    double sum[w] = {};
    const double* re = re_.data() + block * dim_ * w;
    const double* im = im_.data() + block * dim_ * w;
    for (std::uint64_t i = 0; i < dim_; ++i)
      for (std::size_t l = 0; l < w; ++l)
        sum[l] += diagonal[i] * (re[i * w + l] * re[i * w + l] + im[i * w + l] * im[i * w + l]);
    for (std::size_t l = 0; l < w && block * w + l < batch_; ++l) out[block * w + l] = sum[l];
  }
}

}  // namespace pqrl::quantum
