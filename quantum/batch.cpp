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
      phi_re_(dim_ * w),
      phi_im_(dim_ * w),
      lam_re_(dim_ * w),
      lam_im_(dim_ * w),
      lane_m_(dim_ * w),
      lane_d_(circuit_.size() * w),
      parameters_bound_(circuit_.num_parameters() == 0) {
  if (circuit_.num_qubits() > max_batch_qubits) {
    throw std::invalid_argument(fmt::format("batch simulator: {} qubits, at most {}",
                                            circuit_.num_qubits(), max_batch_qubits));
  }
  const auto& ops = circuit_.ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const Angle& a = ops[k].angle;
    if (a.source == AngleSource::constant) {
      cos_[k] = std::cos(0.5 * a.constant);
      sin_[k] = std::sin(0.5 * a.constant);
    }
    if (a.source == AngleSource::scaled_input) scaled_ops_.push_back(static_cast<std::uint32_t>(k));
  }
  // The same passes as Simulator's constructor builds (and apply_all runs).
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const bool fusable = k + 1 < ops.size() && ops[k].gate == Gate::ry &&
                         ops[k + 1].gate == Gate::rz && ops[k].qubit0 == ops[k + 1].qubit0;
    steps_.emplace_back(static_cast<std::uint32_t>(k), fusable);
    if (fusable) ++k;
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
  parameters_since_run_ = true;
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
  if (block_cos_.size() < blocks * scaled_ops_.size() * w) {
    block_cos_.resize(blocks * scaled_ops_.size() * w);
    block_sin_.resize(blocks * scaled_ops_.size() * w);
  }
  inputs_.assign(inputs.begin(), inputs.end());
  for (std::size_t block = 0; block < blocks; ++block) run_block(block);
  parameters_since_run_ = false;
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
  // Kept for the backward pass of this block.
  for (std::size_t j = 0; j < scaled_ops_.size(); ++j) {
    const std::size_t k = scaled_ops_[j], at = (block * scaled_ops_.size() + j) * w;
    std::copy_n(lane_cos_.data() + k * w, w, block_cos_.data() + at);
    std::copy_n(lane_sin_.data() + k * w, w, block_sin_.data() + at);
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

void BatchSimulator::check_gradient_sizes(std::size_t diagonal_size, std::size_t gradients_size,
                                          std::size_t values_size) const {
  const auto p = static_cast<std::size_t>(circuit_.num_parameters());
  if (diagonal_size != dim_ || gradients_size != batch_ * p ||
      (values_size != 0 && values_size != batch_)) {
    throw std::invalid_argument(
        fmt::format("batch gradient: diagonal of length {} (expected {}), gradients of length {} "
                    "(expected {} states × {} parameters), values of length {} (expected {} or 0)",
                    diagonal_size, dim_, gradients_size, batch_, p, values_size, batch_));
  }
  if (parameters_since_run_) {
    throw std::logic_error("batch gradient: parameters were bound after the last run");
  }
}

void BatchSimulator::gradients(std::span<const double> diagonal, std::span<double> gradients,
                               std::span<double> values) {
  check_gradient_sizes(diagonal.size(), gradients.size(), values.size());
  backward(diagonal, false, gradients, values);
}

void BatchSimulator::gradients_per_state(std::span<const double> diagonals,
                                         std::span<double> gradients, std::span<double> values) {
  if (diagonals.size() != batch_ * dim_) {
    throw std::invalid_argument(
        fmt::format("batch gradient: {} diagonal values for {} states of {} amplitudes",
                    diagonals.size(), batch_, dim_));
  }
  check_gradient_sizes(dim_, gradients.size(), values.size());
  backward(diagonals, true, gradients, values);
}

void BatchSimulator::backward(std::span<const double> diagonals, bool per_state,
                              std::span<double> gradients, std::span<double> values) {
  const int n = circuit_.num_qubits();
  const auto& ops = circuit_.ops();
  const auto d = static_cast<std::size_t>(circuit_.input_dim());
  const auto np = static_cast<std::size_t>(circuit_.num_parameters());
  std::fill(gradients.begin(), gradients.end(), 0.0);
  for (std::size_t block = 0; block * w < batch_; ++block) {
    const std::size_t count = std::min(w, batch_ - block * w);
    // The lane angles of this block's run: the fixed ones from cos_/sin_, the encoding
    // ones as run_block computed them.
    for (std::size_t k = 0; k < ops.size(); ++k) {
      std::fill_n(lane_cos_.data() + k * w, w, cos_[k]);
      std::fill_n(lane_sin_.data() + k * w, w, sin_[k]);
    }
    for (std::size_t j = 0; j < scaled_ops_.size(); ++j) {
      const std::size_t k = scaled_ops_[j], at = (block * scaled_ops_.size() + j) * w;
      std::copy_n(block_cos_.data() + at, w, lane_cos_.data() + k * w);
      std::copy_n(block_sin_.data() + at, w, lane_sin_.data() + k * w);
    }
    // M lane by lane (lanes past the batch see M = 0).
    for (std::uint64_t i = 0; i < dim_; ++i) {
      for (std::size_t l = 0; l < w; ++l) {
        const std::size_t b = block * w + l;
        lane_m_[i * w + l] =
            !per_state ? diagonals[i] : (l < count ? diagonals[b * dim_ + i] : 0.0);
      }
    }
    // φ = ψ, λ = Mψ, <M> as AdjointDifferentiator::backward sums it.
    const double* re = re_.data() + block * dim_ * w;
    const double* im = im_.data() + block * dim_ * w;
    double value[w] = {};
    for (std::uint64_t i = 0; i < dim_; ++i) {
      for (std::size_t l = 0; l < w; ++l) {
        const std::size_t at = i * w + l;
        const double r = re[at], q = im[at], m = lane_m_[at];
        phi_re_[at] = r;
        phi_im_[at] = q;
        lam_re_[at] = m * r;
        lam_im_[at] = m * q;
        value[l] += m * (r * r + q * q);
      }
    }
#ifdef PQRL_BATCH_AVX2
    if (use_avx2()) {
      avx2::backward_all(ops, steps_, n, dim_, phi_re_.data(), phi_im_.data(), lam_re_.data(),
                         lam_im_.data(), lane_cos_.data(), lane_sin_.data(), lane_d_.data());
    } else
#endif
    {
      portable::backward_all(ops, steps_, n, dim_, phi_re_.data(), phi_im_.data(), lam_re_.data(),
                             lam_im_.data(), lane_cos_.data(), lane_sin_.data(), lane_d_.data());
    }
    // The chain rule in the walk's order (ops from last to first), as
    // AdjointDifferentiator records: d for θ = p, d·s_j for θ = p·s_j.
    for (std::size_t l = 0; l < count; ++l) {
      const std::size_t b = block * w + l;
      double* g = gradients.data() + b * np;
      for (std::size_t k = ops.size(); k-- > 0;) {
        const Angle& a = ops[k].angle;
        if (a.source == AngleSource::parameter) {
          g[static_cast<std::size_t>(a.parameter)] += lane_d_[k * w + l];
        } else if (a.source == AngleSource::scaled_input) {
          g[static_cast<std::size_t>(a.parameter)] +=
              lane_d_[k * w + l] * inputs_[b * d + static_cast<std::size_t>(a.input)];
        }
      }
      if (!values.empty()) values[b] = value[l];
    }
  }
}

}  // namespace pqrl::quantum
