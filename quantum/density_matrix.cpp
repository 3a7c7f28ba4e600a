#include "pqrl/quantum/density_matrix.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "pqrl/quantum/kernels.hpp"

namespace pqrl::quantum {

namespace {

using kernels::load;
using kernels::store;
using kernels::v2d;

// 2n, the qubits of the vectorised ρ, after refusing n > max_density_qubits (before
// anything of 4^n entries is allocated).
int vectorised_qubits(int n) {
  if (n > max_density_qubits) {
    throw std::invalid_argument(
        fmt::format("density matrix simulator: {} qubits, at most {} (the matrix has 4^n entries)",
                    n, max_density_qubits));
  }
  return 2 * n;
}

// j with a 0 inserted at bit `pos` (the bits from pos up move one place up).
constexpr std::uint64_t insert_zero(std::uint64_t j, unsigned pos) noexcept {
  const std::uint64_t low = j & ((std::uint64_t{1} << pos) - 1);
  return ((j >> pos) << (pos + 1)) | low;
}

}  // namespace

DensityMatrixSimulator::DensityMatrixSimulator(Circuit circuit, NoiseModel noise)
    : simulator_(std::move(circuit)),
      noise_(noise),
      rho_(vectorised_qubits(simulator_.num_qubits())),
      parameters_bound_(simulator_.circuit().num_parameters() == 0),
      input_bound_(simulator_.circuit().input_dim() == 0) {
  check_noise_model(noise_, "density matrix simulator");
}

void DensityMatrixSimulator::bind_parameters(std::span<const double> parameters) {
  simulator_.bind_parameters(parameters);
  parameters_bound_ = true;
}

void DensityMatrixSimulator::bind_input(std::span<const double> input) {
  simulator_.bind_input(input);
  input_bound_ = true;
}

// (1 - 4p/3)·ρ + (2p/3)·tr_q(ρ)⊗I on the 2×2 blocks of qubit bit b: the Kraus sum
// (1-p)ρ + (p/3)(XρX + YρY + ZρZ) by Σ_P PρP = 2 tr_q(ρ)⊗I.
void DensityMatrixSimulator::depolarize1(unsigned b) noexcept {
  const int n = num_qubits();
  const std::uint64_t dim2 = rho_.dimension();
  const std::uint64_t mc = std::uint64_t{1} << b, mr = std::uint64_t{1} << (b + n);
  const double p = noise_.depolarizing1;
  const double keep = 1.0 - 4.0 * p / 3.0, mix = 2.0 * p / 3.0;
  double* a = rho_.real_data();
  kernels::for_quads(dim2, b, b + static_cast<unsigned>(n), [&](std::uint64_t i) {
    double* d0 = a + 2 * i;
    double* d1 = a + 2 * (i | mr | mc);
    double* o0 = a + 2 * (i | mc);
    double* o1 = a + 2 * (i | mr);
    const v2d x0 = load(d0), x1 = load(d1);
    const v2d t = mix * (x0 + x1);
    store(d0, keep * x0 + t);
    store(d1, keep * x1 + t);
    store(o0, keep * load(o0));
    store(o1, keep * load(o1));
  });
}

// (1 - 16p/15)·ρ + (4p/15)·tr_ab(ρ)⊗I on the 4×4 blocks of the pair: the Kraus sum
// (1-p)ρ + (p/15) Σ_{P ≠ I⊗I} PρP by Σ_P PρP = 4 tr_ab(ρ)⊗I.
void DensityMatrixSimulator::depolarize2(unsigned b0, unsigned b1) noexcept {
  const auto n = static_cast<unsigned>(num_qubits());
  const std::uint64_t dim2 = rho_.dimension();
  const double p = noise_.depolarizing2;
  const double keep = 1.0 - 16.0 * p / 15.0, mix = 4.0 * p / 15.0;
  unsigned bits[4] = {b0, b1, b0 + n, b1 + n};
  std::sort(bits, bits + 4);
  const std::uint64_t c0 = std::uint64_t{1} << b0, c1 = std::uint64_t{1} << b1;
  const std::uint64_t r0 = c0 << n, r1 = c1 << n;
  std::uint64_t offsets[16];
  for (int k = 0; k < 16; ++k) {
    offsets[k] = ((k & 1) ? c0 : 0) | ((k & 2) ? c1 : 0) | ((k & 4) ? r0 : 0) | ((k & 8) ? r1 : 0);
  }
  // Diagonal entries of a block: row bits equal column bits (k = 0, 5, 10, 15).
  constexpr int diagonal[4] = {0, 5, 10, 15};
  double* a = rho_.real_data();
  for (std::uint64_t j = 0; j < (dim2 >> 4); ++j) {
    std::uint64_t base = j;
    for (const unsigned pos : bits) base = insert_zero(base, pos);
    v2d t = {0.0, 0.0};
    for (const int k : diagonal) t += load(a + 2 * (base | offsets[k]));
    t = mix * t;
    for (int k = 0; k < 16; ++k) {
      double* e = a + 2 * (base | offsets[k]);
      store(e, keep * load(e));
    }
    for (const int k : diagonal) {
      double* e = a + 2 * (base | offsets[k]);
      store(e, load(e) + t);
    }
  }
}

// K0 ρ K0† + K1 ρ K1† on the 2×2 blocks: [[ρ00 + γρ11, √(1-γ)ρ01], [√(1-γ)ρ10, (1-γ)ρ11]].
void DensityMatrixSimulator::damp(unsigned b) noexcept {
  const int n = num_qubits();
  const std::uint64_t dim2 = rho_.dimension();
  const std::uint64_t mc = std::uint64_t{1} << b, mr = std::uint64_t{1} << (b + n);
  const double g = noise_.amplitude_damping, r = std::sqrt(1.0 - g);
  double* a = rho_.real_data();
  kernels::for_quads(dim2, b, b + static_cast<unsigned>(n), [&](std::uint64_t i) {
    double* d0 = a + 2 * i;
    double* d1 = a + 2 * (i | mr | mc);
    double* o0 = a + 2 * (i | mc);
    double* o1 = a + 2 * (i | mr);
    const v2d x1 = load(d1);
    store(d0, load(d0) + g * x1);
    store(d1, (1.0 - g) * x1);
    store(o0, r * load(o0));
    store(o1, r * load(o1));
  });
}

void DensityMatrixSimulator::run() {
  if (!parameters_bound_) {
    throw std::logic_error("density matrix simulator: run: parameters never bound");
  }
  if (!input_bound_) throw std::logic_error("density matrix simulator: run: input never bound");
  rho_.set_zero_state();
  double* a = rho_.real_data();
  const int n = num_qubits();
  const auto un = static_cast<unsigned>(n);
  const std::uint64_t dim2 = rho_.dimension();
  const auto& ops = simulator_.circuit().ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const Op& op = ops[k];
    const unsigned b0 = bit_of(n, op.qubit0);
    const bool two = is_two_qubit(op.gate);
    const unsigned b1 = two ? bit_of(n, op.qubit1) : 0u;
    const double c = simulator_.cos_half(k), s = simulator_.sin_half(k);
    if (op.gate == Gate::y) {
      // YρY† = (XZ)ρ(XZ)†, XZ real: Z then X on the row bit and on the column bit.
      for (const unsigned bit : {b0 + un, b0}) {
        kernels::z(a, dim2, bit);
        kernels::x(a, dim2, bit);
      }
    } else {
      // Row bits: U. Column bits: conj(U), i.e. s → -s for the complex rotations.
      const double s_conj = op.gate == Gate::ry ? s : -s;
      kernels::apply_gate(a, dim2, op.gate, b0 + un, b1 + un, c, s);
      kernels::apply_gate(a, dim2, op.gate, b0, b1, c, s_conj);
    }
    if (two) {
      if (noise_.depolarizing2 > 0.0) depolarize2(b0, b1);
      if (noise_.amplitude_damping > 0.0) {
        damp(b0);
        damp(b1);
      }
    } else {
      if (noise_.depolarizing1 > 0.0) depolarize1(b0);
      if (noise_.amplitude_damping > 0.0) damp(b0);
    }
  }
}

Eigen::MatrixXcd DensityMatrixSimulator::matrix() const {
  const Eigen::Index dim = Eigen::Index{1} << num_qubits();
  Eigen::MatrixXcd out(dim, dim);
  for (Eigen::Index r = 0; r < dim; ++r)
    for (Eigen::Index c = 0; c < dim; ++c)
      out(r, c) = element(static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(c));
  return out;
}

Eigen::VectorXd DensityMatrixSimulator::probabilities() const {
  const Eigen::Index dim = Eigen::Index{1} << num_qubits();
  Eigen::VectorXd diag(dim);
  for (Eigen::Index i = 0; i < dim; ++i) {
    diag[i] = element(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(i)).real();
  }
  // The confusion matrix is symmetric, so confusing the distribution is the same map
  // as confusing a diagonal observable.
  return noise_.readout > 0.0 ? readout_diagonal(diag, num_qubits(), noise_.readout) : diag;
}

double DensityMatrixSimulator::expectation(const DiagonalObservable& observable) const {
  if (observable.num_qubits() != num_qubits()) {
    throw std::invalid_argument(
        fmt::format("density matrix simulator: observable on {} qubits, the circuit has {}",
                    observable.num_qubits(), num_qubits()));
  }
  return probabilities().dot(observable.diagonal());
}

}  // namespace pqrl::quantum
