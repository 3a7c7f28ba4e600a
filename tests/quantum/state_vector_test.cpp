#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/state_vector.hpp"
#include "tests/quantum/dense_oracle.hpp"

namespace {

using namespace pqrl::quantum;
using ::testing::HasSubstr;

TEST(StateVector, StartsInZeroStateAndChecksSizes) {
  StateVector s(3);
  EXPECT_EQ(s.dimension(), 8u);
  EXPECT_DOUBLE_EQ(s.probability(0), 1.0);
  EXPECT_DOUBLE_EQ(s.norm_squared(), 1.0);
  EXPECT_THROW(StateVector(0), std::invalid_argument);
  EXPECT_THROW((void)StateVector::from_amplitudes(Eigen::VectorXcd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW((void)StateVector::from_amplitudes(Eigen::VectorXcd::Zero(1)),
               std::invalid_argument);
  EXPECT_EQ(StateVector::from_amplitudes(Eigen::VectorXcd::Zero(16)).num_qubits(), 4);
  try {
    (void)s.probability(8);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("index 8 outside [0, 8)"));
  }
  StateVector t(2);
  EXPECT_THROW(t.assign(s), std::invalid_argument);
}

TEST(Observables, ZMaskIsBigEndian) {
  // Z0 on 2 qubits is diag(1, 1, -1, -1): qubit 0 is the high bit.
  const std::vector<int> q0{0};
  EXPECT_EQ(z_mask(2, q0), 0b10u);
  const std::vector<ZTerm> terms{{1.0, {0}}};
  const auto z0 = DiagonalObservable::z_sum(2, terms);
  EXPECT_EQ(z0.diagonal(), (Eigen::Vector4d() << 1, 1, -1, -1).finished());
  EXPECT_THROW((void)z_mask(2, std::vector<int>{2}), std::invalid_argument);
  EXPECT_THROW((void)z_mask(2, std::vector<int>{1, 1}), std::invalid_argument);
}

TEST(Observables, ZSumsAndProjectorsMatchDenseOperators) {
  using pqrl::testing::on_two;
  using pqrl::testing::pauli;
  pqrl::Rng rng(31);
  const int n = 4;
  const std::vector<ZTerm> terms{{0.5, {0, 3}}, {-1.25, {2}}, {2.0, {}}};
  const auto m = DiagonalObservable::z_sum(n, terms);
  const Eigen::MatrixXcd dense = 0.5 * on_two(n, 0, pauli('Z'), 3, pauli('Z')) -
                                 1.25 * pqrl::testing::on_qubit(n, 2, pauli('Z')) +
                                 2.0 * Eigen::MatrixXcd::Identity(16, 16);
  const Eigen::VectorXcd v = pqrl::testing::random_state(n, rng);
  const StateVector s = StateVector::from_amplitudes(v);
  EXPECT_NEAR(m.expectation(s), (v.adjoint() * dense * v)(0).real(), 1e-13);
  EXPECT_NEAR(m.norm(), 3.75, 1e-15);
  const std::vector<int> zq{0, 3};
  EXPECT_NEAR(expectation_z(s, z_mask(n, zq)),
              (v.adjoint() * on_two(n, 0, pauli('Z'), 3, pauli('Z')) * v)(0).real(), 1e-13);
  const std::vector<std::uint64_t> basis{1, 5, 14};
  const auto p = DiagonalObservable::projector(n, basis);
  EXPECT_NEAR(p.expectation(s), std::norm(v[1]) + std::norm(v[5]) + std::norm(v[14]), 1e-15);
  EXPECT_THROW((void)DiagonalObservable::projector(n, std::vector<std::uint64_t>{16}),
               std::invalid_argument);
  EXPECT_THROW((void)DiagonalObservable::projector(n, std::vector<std::uint64_t>{3, 3}),
               std::invalid_argument);
  EXPECT_THROW((void)p.expectation(StateVector(3)), std::invalid_argument);
}

}  // namespace
