#pragma once
// Independent truth for the simulator tests: every gate as a dense 2^n × 2^n
// matrix built from Kronecker products of 2×2 matrices (qubit 0 is the leftmost
// factor, i.e. the most significant index bit), rotations as cos·I - i sin·P.
// Deliberately naive: no bit tricks shared with the kernels.
#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/quantum/circuit.hpp"

namespace pqrl::testing {

using Matrix = Eigen::MatrixXcd;
using cd = std::complex<double>;

inline Matrix kron(const Matrix& a, const Matrix& b) {
  Matrix out(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      out.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  return out;
}

inline Matrix pauli(char p) {
  Matrix m(2, 2);
  const cd i(0, 1);
  switch (p) {
    case 'I':
      m << 1, 0, 0, 1;
      break;
    case 'X':
      m << 0, 1, 1, 0;
      break;
    case 'Y':
      m << 0, -i, i, 0;
      break;
    case 'Z':
      m << 1, 0, 0, -1;
      break;
    case 'H':
      m << 1, 1, 1, -1;
      m /= std::sqrt(2.0);
      break;
    case '0':
      m << 1, 0, 0, 0;
      break;  // |0><0|
    case '1':
      m << 0, 0, 0, 1;
      break;  // |1><1|
  }
  return m;
}

/// ⊗_q factors[q], qubit 0 leftmost.
inline Matrix tensor(const std::vector<Matrix>& factors) {
  Matrix out = Matrix::Identity(1, 1);
  for (const auto& f : factors) out = kron(out, f);
  return out;
}

/// The 1-qubit matrix m on qubit q of n.
inline Matrix on_qubit(int n, int q, const Matrix& m) {
  std::vector<Matrix> f(static_cast<std::size_t>(n), pauli('I'));
  f[static_cast<std::size_t>(q)] = m;
  return tensor(f);
}

/// P_a ⊗ P_b on qubits a, b of n.
inline Matrix on_two(int n, int a, const Matrix& ma, int b, const Matrix& mb) {
  std::vector<Matrix> f(static_cast<std::size_t>(n), pauli('I'));
  f[static_cast<std::size_t>(a)] = ma;
  f[static_cast<std::size_t>(b)] = mb;
  return tensor(f);
}

/// Dense matrix of one gate with angle theta.
inline Matrix dense_gate(int n, const quantum::Op& op, double theta) {
  using quantum::Gate;
  const Matrix id = Matrix::Identity(Eigen::Index{1} << n, Eigen::Index{1} << n);
  const cd i(0, 1);
  const double c = std::cos(theta / 2), s = std::sin(theta / 2);
  switch (op.gate) {
    case Gate::h:
      return on_qubit(n, op.qubit0, pauli('H'));
    case Gate::x:
      return on_qubit(n, op.qubit0, pauli('X'));
    case Gate::y:
      return on_qubit(n, op.qubit0, pauli('Y'));
    case Gate::z:
      return on_qubit(n, op.qubit0, pauli('Z'));
    case Gate::rx:
      return c * id - i * s * on_qubit(n, op.qubit0, pauli('X'));
    case Gate::ry:
      return c * id - i * s * on_qubit(n, op.qubit0, pauli('Y'));
    case Gate::rz:
      return c * id - i * s * on_qubit(n, op.qubit0, pauli('Z'));
    case Gate::cz:
      return on_two(n, op.qubit0, pauli('0'), op.qubit1, pauli('I')) +
             on_two(n, op.qubit0, pauli('1'), op.qubit1, pauli('Z'));
    case Gate::cnot:
      return on_two(n, op.qubit0, pauli('0'), op.qubit1, pauli('I')) +
             on_two(n, op.qubit0, pauli('1'), op.qubit1, pauli('X'));
    case Gate::rzz:
      return c * id - i * s * on_two(n, op.qubit0, pauli('Z'), op.qubit1, pauli('Z'));
  }
  return id;
}

/// Angle of an op for parameters p and input x.
inline double op_angle(const quantum::Op& op, const std::vector<double>& p,
                       const std::vector<double>& x) {
  using quantum::AngleSource;
  switch (op.angle.source) {
    case AngleSource::none:
      return 0.0;
    case AngleSource::constant:
      return op.angle.constant;
    case AngleSource::parameter:
      return p[static_cast<std::size_t>(op.angle.parameter)];
    case AngleSource::scaled_input:
      return p[static_cast<std::size_t>(op.angle.parameter)] *
             x[static_cast<std::size_t>(op.angle.input)];
  }
  return 0.0;
}

/// Dense unitary of a whole circuit: the product of its gates, last gate leftmost.
inline Matrix dense_circuit(const quantum::Circuit& c, const std::vector<double>& p,
                            const std::vector<double>& x) {
  const Eigen::Index dim = Eigen::Index{1} << c.num_qubits();
  Matrix u = Matrix::Identity(dim, dim);
  for (const auto& op : c.ops()) u = dense_gate(c.num_qubits(), op, op_angle(op, p, x)) * u;
  return u;
}

/// The column U|0…0>.
inline Eigen::VectorXcd dense_state(const quantum::Circuit& c, const std::vector<double>& p,
                                    const std::vector<double>& x) {
  return dense_circuit(c, p, x).col(0);
}

/// A random normalised state with Gaussian amplitudes.
inline Eigen::VectorXcd random_state(int n, Rng& rng) {
  Eigen::VectorXcd v(Eigen::Index{1} << n);
  for (auto& a : v) a = cd(standard_normal(rng), standard_normal(rng));
  return v / v.norm();
}

}  // namespace pqrl::testing
