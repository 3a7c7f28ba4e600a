#include "learners/quantum/adjoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "learners/quantum/kernels.hpp"

namespace pqrl::learners::quantum {

AdjointDifferentiator::AdjointDifferentiator(int num_qubits) : phi_(num_qubits), lambda_(num_qubits) {}

double AdjointDifferentiator::gradient(const Simulator& simulator, std::span<const double> diagonal,
                                       std::span<double> gradient) {
  if (gradient.size() != static_cast<std::size_t>(simulator.circuit().num_parameters())) {
    throw std::invalid_argument(fmt::format(
        "learners::quantum::AdjointDifferentiator::gradient: gradient of length {}, the circuit has {} parameters",
        gradient.size(), simulator.circuit().num_parameters()));
  }
  return backward(simulator, diagonal, gradient, true);
}

double AdjointDifferentiator::gradient(const Simulator& simulator, const DiagonalObservable& observable,
                                       Eigen::VectorXd& gradient) {
  gradient.resize(simulator.circuit().num_parameters());
  return this->gradient(simulator, observable.span(),
                        std::span<double>(gradient.data(), static_cast<std::size_t>(gradient.size())));
}

double AdjointDifferentiator::angle_gradient(const Simulator& simulator, std::span<const double> diagonal,
                                             std::span<double> per_op) {
  if (per_op.size() != simulator.circuit().size()) {
    throw std::invalid_argument(fmt::format(
        "learners::quantum::AdjointDifferentiator::angle_gradient: output of length {}, the circuit has {} ops",
        per_op.size(), simulator.circuit().size()));
  }
  return backward(simulator, diagonal, per_op, false);
}

void AdjointDifferentiator::jacobian(const Simulator& simulator, std::span<const DiagonalObservable> observables,
                                     Eigen::MatrixXd& jacobian) {
  const int p = simulator.circuit().num_parameters();
  jacobian.resize(static_cast<Eigen::Index>(observables.size()), p);
  Eigen::VectorXd row(p);
  for (std::size_t a = 0; a < observables.size(); ++a) {
    gradient(simulator, observables[a], row);
    jacobian.row(static_cast<Eigen::Index>(a)) = row.transpose();
  }
}

double AdjointDifferentiator::backward(const Simulator& simulator, std::span<const double> diagonal,
                                       std::span<double> out, bool per_parameter) {
  const int n = simulator.num_qubits();
  if (n != phi_.num_qubits()) {
    throw std::invalid_argument(fmt::format(
        "learners::quantum::AdjointDifferentiator: {}-qubit circuit, {}-qubit workspace", n, phi_.num_qubits()));
  }
  const std::uint64_t dim = std::uint64_t{1} << n;
  if (diagonal.size() != dim) {
    throw std::invalid_argument(fmt::format(
        "learners::quantum::AdjointDifferentiator: observable diagonal of length {}, expected {}", diagonal.size(),
        dim));
  }
  std::fill(out.begin(), out.end(), 0.0);
  const double* psi = simulator.state().real_data();
  double* phi = phi_.real_data();
  double* lam = lambda_.real_data();
  double value = 0.0;
  for (std::uint64_t i = 0; i < dim; ++i) {
    const double r = psi[2 * i], im = psi[2 * i + 1], m = diagonal[i];
    phi[2 * i] = r;
    phi[2 * i + 1] = im;
    lam[2 * i] = m * r;
    lam[2 * i + 1] = m * im;
    value += m * (r * r + im * im);
  }
  const auto& ops = simulator.circuit().ops();
  std::size_t first = ops.size();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const AngleSource src = ops[k].angle.source;
    if (src == AngleSource::parameter || src == AngleSource::scaled_input) {
      first = k;
      break;
    }
  }
  const auto input = simulator.input();
  for (std::size_t k = ops.size(); k-- > first;) {
    const Op& op = ops[k];
    const AngleSource src = op.angle.source;
    if (src == AngleSource::parameter || src == AngleSource::scaled_input) {
      const unsigned b0 = bit_of(n, op.qubit0);
      double d = 0.0;
      switch (op.gate) {
        case Gate::rx: d = kernels::im_inner_x(lam, phi, dim, b0); break;
        case Gate::ry: d = kernels::im_inner_y(lam, phi, dim, b0); break;
        case Gate::rz: d = kernels::im_inner_z(lam, phi, dim, b0); break;
        case Gate::rzz: d = kernels::im_inner_zz(lam, phi, dim, b0, bit_of(n, op.qubit1)); break;
        default: break;
      }
      if (!per_parameter) {
        out[k] = d;
      } else if (src == AngleSource::parameter) {
        out[static_cast<std::size_t>(op.angle.parameter)] += d;
      } else {
        out[static_cast<std::size_t>(op.angle.parameter)] += d * input[static_cast<std::size_t>(op.angle.input)];
      }
    }
    if (k == first) break;  // nothing before the first trainable op needs un-applying
    simulator.apply_op(k, phi, true);
    simulator.apply_op(k, lam, true);
  }
  return value;
}

}  // namespace pqrl::learners::quantum
