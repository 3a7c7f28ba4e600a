#include "envs/pqc_labeller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pqrl::envs {

namespace {

using Complex = std::complex<double>;
using Amplitudes = std::array<Complex, 4>;
using Matrix2 = std::array<Complex, 4>;

// Rz(b)·Ry(a): Ry(a) = [[c, −s], [s, c]] with c = cos(a/2), s = sin(a/2), then
// Rz(b) = diag(e^{−ib/2}, e^{ib/2}) scales the rows.
Matrix2 rz_ry(double a, double b) {
  const double c = std::cos(a / 2);
  const double s = std::sin(a / 2);
  const Complex bottom(std::cos(b / 2), std::sin(b / 2));
  const Complex top = std::conj(bottom);
  return {top * c, top * -s, bottom * s, bottom * c};
}

// Applies the 2×2 matrix m to qubit q (qubit 0 = most significant bit).
void apply(Amplitudes& psi, int q, const Matrix2& m) {
  const int stride = q == 0 ? 2 : 1;
  for (int i : {0, q == 0 ? 1 : 2}) {
    const Complex a0 = psi[static_cast<std::size_t>(i)];
    const Complex a1 = psi[static_cast<std::size_t>(i + stride)];
    psi[static_cast<std::size_t>(i)] = m[0] * a0 + m[1] * a1;
    psi[static_cast<std::size_t>(i + stride)] = m[2] * a0 + m[3] * a1;
  }
}

}  // namespace

PqcLabeller::PqcLabeller(const Eigen::VectorXd& phi, const Eigen::VectorXd& lambda) : phi_(phi), lambda_(lambda) {
  if (phi.size() != num_phi || lambda.size() != num_lambda) {
    throw std::invalid_argument(fmt::format("envs::PqcLabeller: {} phi and {} lambda parameters, expected {} and {}",
                                            phi.size(), lambda.size(), num_phi, num_lambda));
  }
  if (!phi.allFinite() || !lambda.allFinite()) {
    throw std::invalid_argument("envs::PqcLabeller: parameters must be finite");
  }
  for (int l = 0; l <= depth; ++l) {
    for (int q = 0; q < num_qubits; ++q) {
      const int k = (l * num_qubits + q) * 2;
      variational_[static_cast<std::size_t>(l * num_qubits + q)] = rz_ry(phi_[k], phi_[k + 1]);
    }
  }
}

PqcLabeller PqcLabeller::from_seed(std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd phi(num_phi);
  for (int k = 0; k < num_phi; ++k) phi[k] = uniform(rng, 0.0, std::numbers::pi);
  return PqcLabeller(phi, Eigen::VectorXd::Ones(num_lambda));
}

std::array<std::complex<double>, 4> PqcLabeller::amplitudes(double s0, double s1) const {
  Amplitudes psi{Complex(0.5), Complex(0.5), Complex(0.5), Complex(0.5)};  // H⊗H|00⟩
  const double s[2] = {s0, s1};
  for (int l = 0; l < depth; ++l) {
    for (int q = 0; q < num_qubits; ++q) apply(psi, q, variational_[static_cast<std::size_t>(l * num_qubits + q)]);
    psi[3] = -psi[3];  // CZ(0, 1)
    for (int q = 0; q < num_qubits; ++q) {
      const int k = (l * num_qubits + q) * 2;
      apply(psi, q, rz_ry(lambda_[k] * s[q], lambda_[k + 1] * s[q]));
    }
  }
  for (int q = 0; q < num_qubits; ++q) apply(psi, q, variational_[static_cast<std::size_t>(depth * num_qubits + q)]);
  return psi;
}

std::array<double, 2> PqcLabeller::probabilities(double s0, double s1) const {
  const Amplitudes psi = amplitudes(s0, s1);
  return {std::norm(psi[0]) + std::norm(psi[3]), std::norm(psi[1]) + std::norm(psi[2])};
}

int PqcLabeller::label(double s0, double s1) const {
  const auto p = probabilities(s0, s1);
  return p[0] >= p[1] ? 0 : 1;
}

double PqcLabeller::margin_of(double s0, double s1) const { return std::abs(probabilities(s0, s1)[0] - 0.5); }

double pqc_state_range() { return 2 * std::numbers::pi; }

void check_margin(std::string_view where, const PqcLabeller& labeller, double margin) {
  if (!(margin >= 0.0 && margin < 0.5)) {
    throw std::invalid_argument(fmt::format("{}: margin {} outside [0, 0.5)", where, margin));
  }
  constexpr int grid = 64;
  double best = 0.0;
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      const double s0 = (i + 0.5) * pqc_state_range() / grid;
      const double s1 = (j + 0.5) * pqc_state_range() / grid;
      best = std::max(best, labeller.margin_of(s0, s1));
      if (best >= margin) return;
    }
  }
  throw std::invalid_argument(
      fmt::format("{}: margin {} leaves no state (the largest margin on a 64x64 grid is {})", where, margin, best));
}

LabelledPqcState draw_labelled_pqc_state(const PqcLabeller& labeller, double margin, Rng& rng) {
  constexpr int max_draws = 1'000'000;
  for (int n = 0; n < max_draws; ++n) {
    const double s0 = uniform(rng, 0.0, pqc_state_range());
    const double s1 = uniform(rng, 0.0, pqc_state_range());
    const auto p = labeller.probabilities(s0, s1);
    // The same expressions as margin_of() and label(), on one evaluation.
    if (std::abs(p[0] - 0.5) >= margin) return {Eigen::Vector2d(s0, s1), p[0] >= p[1] ? 0 : 1};
  }
  throw std::runtime_error(fmt::format("envs::draw_pqc_state: no state of margin {} in {} draws", margin, max_draws));
}

Eigen::Vector2d draw_pqc_state(const PqcLabeller& labeller, double margin, Rng& rng) {
  return draw_labelled_pqc_state(labeller, margin, rng).s;
}

}  // namespace pqrl::envs
