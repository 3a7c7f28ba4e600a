// Pauli-string observables against dense Kronecker products of the 2×2 Pauli matrices
// (qubit 0 the leftmost factor: Cirq's big-endian order).
#include "pqrl/quantum/pauli.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <complex>
#include <stdexcept>

#include "pqrl/core/random.hpp"

namespace {

using pqrl::quantum::PauliSum;
using pqrl::quantum::PauliTerm;
using pqrl::quantum::StateVector;
using cd = std::complex<double>;

Eigen::Matrix2cd pauli(char c) {
  Eigen::Matrix2cd m;
  switch (c) {
    case 'X':
      m << 0, 1, 1, 0;
      break;
    case 'Y':
      m << 0, cd(0, -1), cd(0, 1), 0;
      break;
    case 'Z':
      m << 1, 0, 0, -1;
      break;
    default:
      m << 1, 0, 0, 1;
  }
  return m;
}

Eigen::MatrixXcd kron(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  Eigen::MatrixXcd out(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      out.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  return out;
}

Eigen::MatrixXcd dense_reference(int n, const std::vector<PauliTerm>& terms) {
  const Eigen::Index dim = Eigen::Index{1} << n;
  Eigen::MatrixXcd sum = Eigen::MatrixXcd::Zero(dim, dim);
  for (const auto& t : terms) {
    Eigen::MatrixXcd m = Eigen::MatrixXcd::Identity(1, 1);
    for (char c : t.paulis) m = kron(m, pauli(c));
    sum += t.coefficient * m;
  }
  return sum;
}

StateVector random_state(int n, pqrl::Rng& rng) {
  Eigen::VectorXcd a(Eigen::Index{1} << n);
  for (Eigen::Index i = 0; i < a.size(); ++i)
    a[i] = cd(pqrl::standard_normal(rng), pqrl::standard_normal(rng));
  return StateVector::from_amplitudes(a / a.norm());
}

TEST(PauliSum, ExpectationApplyAndMatrixEqualDenseKroneckerReference) {
  pqrl::Rng rng(12);
  const char letters[] = {'I', 'X', 'Y', 'Z'};
  for (int n : {1, 2, 3, 5}) {
    for (int trial = 0; trial < 8; ++trial) {
      std::vector<PauliTerm> terms;
      for (int t = 0; t < 3; ++t) {
        std::string s;
        for (int q = 0; q < n; ++q) s += letters[pqrl::uniform_below(rng, 4)];
        terms.push_back({pqrl::standard_normal(rng), s});
      }
      const PauliSum o(n, terms);
      const Eigen::MatrixXcd reference = dense_reference(n, terms);
      ASSERT_LE((o.dense() - reference).cwiseAbs().maxCoeff(), 1e-12);
      const StateVector psi = random_state(n, rng);
      const Eigen::VectorXcd applied = reference * psi.amplitudes();
      EXPECT_LE((o.apply(psi) - applied).cwiseAbs().maxCoeff(), 1e-12);
      const cd expected = psi.amplitudes().dot(applied);  // conjugates the first
      EXPECT_NEAR(o.expectation(psi), expected.real(), 1e-12);
      EXPECT_NEAR(expected.imag(), 0.0, 1e-12);  // Hermitian
    }
  }
}

TEST(PauliSum, HandComputedStates) {
  // |+⟩ ⊗ |0⟩: ⟨X⊗I⟩ = 1, ⟨I⊗Z⟩ = 1, ⟨Y⊗I⟩ = 0, ⟨X⊗X⟩ = 0.
  Eigen::VectorXcd a = Eigen::VectorXcd::Zero(4);
  a[0] = a[2] = 1 / std::sqrt(2.0);  // qubit 0 is the high bit
  const StateVector plus_zero = StateVector::from_amplitudes(a);
  EXPECT_NEAR(PauliSum(2, {{1.0, "XI"}}).expectation(plus_zero), 1.0, 1e-15);
  EXPECT_NEAR(PauliSum(2, {{1.0, "IZ"}}).expectation(plus_zero), 1.0, 1e-15);
  EXPECT_NEAR(PauliSum(2, {{1.0, "YI"}}).expectation(plus_zero), 0.0, 1e-15);
  EXPECT_NEAR(PauliSum(2, {{1.0, "XX"}}).expectation(plus_zero), 0.0, 1e-15);
  // (|0⟩ + i|1⟩)/√2 is Y's +1 eigenstate.
  const StateVector y_plus = StateVector::from_amplitudes(
      (Eigen::VectorXcd(2) << 1 / std::sqrt(2.0), cd(0, 1 / std::sqrt(2.0))).finished());
  EXPECT_NEAR(PauliSum(1, {{0.5, "Y"}, {2.0, "I"}}).expectation(y_plus), 2.5, 1e-15);
  EXPECT_TRUE(PauliSum(2, {{1.0, "ZZ"}, {1.0, "IZ"}}).diagonal());
  EXPECT_FALSE(PauliSum(2, {{1.0, "ZX"}}).diagonal());
}

TEST(PauliSum, BadTermsNameTheValue) {
  try {
    PauliSum(2, {{1.0, "XQ"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("letter 'Q'"));
  }
  try {
    PauliSum(3, {{1.0, "XZ"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'XZ' has 2 letters for 3 qubits"));
  }
  EXPECT_THROW(PauliSum(0, {}), std::invalid_argument);
  EXPECT_THROW(PauliSum(1, {{1.0, "X"}}).expectation(StateVector(2)), std::invalid_argument);
}

}  // namespace
