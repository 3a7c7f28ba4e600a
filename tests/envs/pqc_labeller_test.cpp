// The 4-amplitude evaluator of the generating PQC against a dense-matrix computation
// written here from the gate definitions (R_P(θ) = cos(θ/2)·I − i·sin(θ/2)·P, Kronecker
// products with qubit 0 as the most significant factor), and against hand-derived cases.
#include "pqrl/envs/pqc_labeller.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

namespace {

using pqrl::envs::PqcLabeller;
using Matrix2 = Eigen::Matrix2cd;
using Matrix4 = Eigen::Matrix4cd;
using Complex = std::complex<double>;
constexpr double pi = std::numbers::pi;

Matrix4 kron(const Matrix2& a, const Matrix2& b) {
  Matrix4 out;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) out(2 * i + k, 2 * j + l) = a(i, j) * b(k, l);
  return out;
}

Matrix2 rotation(const Matrix2& pauli, double theta) {
  return std::cos(theta / 2) * Matrix2::Identity() - Complex(0, 1) * std::sin(theta / 2) * pauli;
}

Matrix2 pauli_y() {
  Matrix2 y;
  y << 0, Complex(0, -1), Complex(0, 1), 0;
  return y;
}
Matrix2 pauli_z() {
  Matrix2 z;
  z << 1, 0, 0, -1;
  return z;
}
Matrix4 on(int qubit, const Matrix2& gate) {
  return qubit == 0 ? kron(gate, Matrix2::Identity()) : kron(Matrix2::Identity(), gate);
}

// The circuit of the header comment as a product of dense 4×4 matrices.
Eigen::Vector4cd dense_state(const Eigen::VectorXd& phi, const Eigen::VectorXd& lambda, double s0,
                             double s1) {
  Matrix2 h;
  h << 1, 1, 1, -1;
  h /= std::sqrt(2.0);
  const Matrix4 cz = Eigen::Vector4cd(1, 1, 1, -1).asDiagonal();
  const double s[2] = {s0, s1};
  Eigen::Vector4cd psi = Eigen::Vector4cd::Zero();
  psi[0] = 1;
  psi = kron(h, h) * psi;
  auto variational = [&](int l) {
    for (int q = 0; q < 2; ++q) {
      psi = on(q, rotation(pauli_y(), phi[(l * 2 + q) * 2])) * psi;
      psi = on(q, rotation(pauli_z(), phi[(l * 2 + q) * 2 + 1])) * psi;
    }
  };
  for (int l = 0; l < 4; ++l) {
    variational(l);
    psi = cz * psi;
    for (int q = 0; q < 2; ++q) {
      psi = on(q, rotation(pauli_y(), lambda[(l * 2 + q) * 2] * s[q])) * psi;
      psi = on(q, rotation(pauli_z(), lambda[(l * 2 + q) * 2 + 1] * s[q])) * psi;
    }
  }
  variational(4);
  return psi;
}

TEST(PqcLabeller, AgreesWithDenseMatricesOnRandomParametersAndInputs) {
  pqrl::Rng rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd phi(20), lambda(16);
    for (auto& x : phi) x = pqrl::uniform(rng, -2 * pi, 2 * pi);
    for (auto& x : lambda) x = pqrl::uniform(rng, -2, 2);
    const PqcLabeller labeller(phi, lambda);
    const double s0 = pqrl::uniform(rng, 0, 2 * pi), s1 = pqrl::uniform(rng, 0, 2 * pi);
    const Eigen::Vector4cd want = dense_state(phi, lambda, s0, s1);
    const auto got = labeller.amplitudes(s0, s1);
    for (int i = 0; i < 4; ++i)
      EXPECT_LT(std::abs(got[static_cast<std::size_t>(i)] - want[i]), 1e-13);
    const Matrix4 even = Eigen::Vector4cd(1, 0, 0, 1).asDiagonal();
    const Matrix4 odd = Eigen::Vector4cd(0, 1, 1, 0).asDiagonal();
    const auto p = labeller.probabilities(s0, s1);
    EXPECT_NEAR(p[0], (want.adjoint() * even * want)(0, 0).real(), 1e-13);
    EXPECT_NEAR(p[1], (want.adjoint() * odd * want)(0, 0).real(), 1e-13);
    EXPECT_NEAR(p[0] + p[1], 1.0, 1e-14);
    EXPECT_EQ(labeller.label(s0, s1), p[0] >= p[1] ? 0 : 1);
    EXPECT_NEAR(labeller.margin_of(s0, s1), std::abs(p[0] - 0.5), 1e-15);
  }
}

TEST(PqcLabeller, HandDerivedCircuits) {
  // All angles 0: H⊗H|00⟩ = |++⟩, CZ⁴ = I, so π_env(0|s) = |½|² + |½|² = ½ for any s with λ = 0.
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(20), lambda = Eigen::VectorXd::Zero(16);
  EXPECT_NEAR(PqcLabeller(phi, lambda).probabilities(1.0, 2.0)[0], 0.5, 1e-15);
  // Final Ry(π/2) on qubit 0 and Ry(−π/2) on qubit 1: Ry(π/2)|+⟩ = |1⟩, Ry(−π/2)|+⟩ = |0⟩,
  // so the state is |10⟩, index 2 with qubit 0 the most significant bit: odd parity.
  phi[(8 + 0) * 2] = pi / 2;
  phi[(8 + 1) * 2] = -pi / 2;
  const PqcLabeller odd(phi, lambda);
  const auto amplitudes = odd.amplitudes(0.3, 0.4);
  EXPECT_NEAR(std::abs(amplitudes[2]), 1.0, 1e-15);
  EXPECT_NEAR(odd.probabilities(0.3, 0.4)[1], 1.0, 1e-15);
  EXPECT_EQ(odd.label(0.3, 0.4), 1);
  EXPECT_NEAR(odd.margin_of(0.3, 0.4), 0.5, 1e-15);
  // Both Ry(π/2): |11⟩, even parity, label 0.
  phi[(8 + 1) * 2] = pi / 2;
  EXPECT_NEAR(std::abs(PqcLabeller(phi, lambda).amplitudes(0.3, 0.4)[3]), 1.0, 1e-15);
  EXPECT_EQ(PqcLabeller(phi, lambda).label(0.3, 0.4), 0);
  // The input enters through λ·s. Only λ = 1 for the Ry of qubit 0 in the last encoding
  // layer (after all four CZs, so the state there is still |++⟩): s0 = π makes it
  // Ry(π)|+⟩ = −|−⟩, and the final Ry(π/2) takes |−⟩ to |0⟩: the state is |01⟩ (odd),
  // while s0 = 0 leaves |11⟩ (even). s1, whose λ are 0, changes nothing.
  lambda[(3 * 2 + 0) * 2] = 1;
  const PqcLabeller encoded(phi, lambda);
  EXPECT_NEAR(encoded.probabilities(0.0, 0.0)[0], 1.0, 1e-15);
  EXPECT_NEAR(encoded.probabilities(0.0, 2.5)[0], 1.0, 1e-15);
  EXPECT_NEAR(encoded.probabilities(pi, 0.0)[0], 0.0, 1e-15);
  EXPECT_NEAR(std::abs(encoded.amplitudes(pi, 0.0)[1]), 1.0, 1e-15);
}

TEST(PqcLabeller, SeedFixesTheParameters) {
  const PqcLabeller a = PqcLabeller::from_seed(5), b = PqcLabeller::from_seed(5),
                    c = PqcLabeller::from_seed(6);
  EXPECT_EQ(a.phi(), b.phi());
  EXPECT_NE(a.phi(), c.phi());
  EXPECT_EQ(a.lambda(), Eigen::VectorXd::Ones(16));
  // φ[k] = uniform(rng, 0, π) in layout order from Rng(seed).
  pqrl::Rng rng(5);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(a.phi()[k], pqrl::uniform(rng, 0.0, pi));
  EXPECT_GE(a.phi().minCoeff(), 0.0);
  EXPECT_LT(a.phi().maxCoeff(), pi);
}

TEST(PqcLabeller, RejectsBadParameters) {
  EXPECT_THAT([] { PqcLabeller(Eigen::VectorXd::Zero(19), Eigen::VectorXd::Zero(16)); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("19 phi and 16 lambda")));
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(20);
  phi[3] = INFINITY;
  EXPECT_THROW(PqcLabeller(phi, Eigen::VectorXd::Zero(16)), std::invalid_argument);
}

TEST(PqcLabeller, MarginCheckRejectsImpossibleMargins) {
  const PqcLabeller labeller = PqcLabeller::from_seed(0);
  EXPECT_NO_THROW(pqrl::envs::check_margin("here", labeller, 0.1));
  EXPECT_THAT([&] { pqrl::envs::check_margin("here", labeller, 0.5); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::HasSubstr("here: margin 0.5 outside [0, 0.5)")));
  EXPECT_THROW(pqrl::envs::check_margin("here", labeller, -0.1), std::invalid_argument);
  // The all-zero circuit has margin 0 everywhere: any positive margin is impossible.
  const PqcLabeller flat(Eigen::VectorXd::Zero(20), Eigen::VectorXd::Zero(16));
  EXPECT_THAT(
      [&] { pqrl::envs::check_margin("there", flat, 0.05); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("leaves no state")));
  EXPECT_NO_THROW(pqrl::envs::check_margin("there", flat, 0.0));
}

}  // namespace
