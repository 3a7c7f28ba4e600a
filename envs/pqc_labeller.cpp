#include "pqrl/envs/pqc_labeller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pqrl::envs {

namespace {

// The circuit of the file comment on the parameter vector [φ (20), λ (16)]: the
// encoding angles are p[20 + k]·s_q, so one Simulator binds φ and λ once and each
// state s only rebinds the input.
quantum::Circuit labeller_circuit() {
  constexpr int n = PqcLabeller::num_qubits;
  quantum::Circuit c(n, PqcLabeller::num_phi + PqcLabeller::num_lambda, n);
  for (int q = 0; q < n; ++q) c.h(q);
  auto variational = [&](int l) {
    for (int q = 0; q < n; ++q) {
      const int k = (l * n + q) * 2;
      c.ry(q, quantum::Angle::trainable(k));
      c.rz(q, quantum::Angle::trainable(k + 1));
    }
  };
  for (int l = 0; l < PqcLabeller::depth; ++l) {
    variational(l);
    c.cz(0, 1);
    for (int q = 0; q < n; ++q) {
      const int k = PqcLabeller::num_phi + (l * n + q) * 2;
      c.ry(q, quantum::Angle::scaled_input(k, q));
      c.rz(q, quantum::Angle::scaled_input(k + 1, q));
    }
  }
  variational(PqcLabeller::depth);
  return c;
}

}  // namespace

PqcLabeller::PqcLabeller(const Eigen::VectorXd& phi, const Eigen::VectorXd& lambda)
    : phi_(phi), lambda_(lambda), simulator_(labeller_circuit()) {
  if (phi.size() != num_phi || lambda.size() != num_lambda) {
    throw std::invalid_argument(
        fmt::format("PQC labeller: {} phi and {} lambda parameters, expected {} and {}", phi.size(),
                    lambda.size(), num_phi, num_lambda));
  }
  if (!phi.allFinite() || !lambda.allFinite()) {
    throw std::invalid_argument("PQC labeller: parameters must be finite");
  }
  Eigen::VectorXd parameters(num_phi + num_lambda);
  parameters << phi_, lambda_;
  simulator_.bind_parameters({parameters.data(), static_cast<std::size_t>(parameters.size())});
}

PqcLabeller PqcLabeller::from_seed(std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd phi(num_phi);
  for (int k = 0; k < num_phi; ++k) phi[k] = uniform(rng, 0.0, std::numbers::pi);
  return PqcLabeller(phi, Eigen::VectorXd::Ones(num_lambda));
}

std::array<std::complex<double>, 4> PqcLabeller::amplitudes(double s0, double s1) const {
  const double s[2] = {s0, s1};
  simulator_.bind_input(s);
  simulator_.run();
  const auto& psi = simulator_.state().amplitudes();
  return {psi[0], psi[1], psi[2], psi[3]};
}

std::array<double, 2> PqcLabeller::probabilities(double s0, double s1) const {
  const auto psi = amplitudes(s0, s1);
  return {std::norm(psi[0]) + std::norm(psi[3]), std::norm(psi[1]) + std::norm(psi[2])};
}

int PqcLabeller::label(double s0, double s1) const {
  const auto p = probabilities(s0, s1);
  return p[0] >= p[1] ? 0 : 1;
}

double PqcLabeller::margin_of(double s0, double s1) const {
  return std::abs(probabilities(s0, s1)[0] - 0.5);
}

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
      fmt::format("{}: margin {} leaves no state (the largest margin on a 64x64 grid is {})", where,
                  margin, best));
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
  throw std::runtime_error(
      fmt::format("draw_pqc_state: no state of margin {} in {} draws", margin, max_draws));
}

Eigen::Vector2d draw_pqc_state(const PqcLabeller& labeller, double margin, Rng& rng) {
  return draw_labelled_pqc_state(labeller, margin, rng).s;
}

}  // namespace pqrl::envs
