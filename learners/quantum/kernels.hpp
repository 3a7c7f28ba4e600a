#pragma once
/// \file
/// Unchecked gate kernels on raw interleaved amplitudes: `a` points to 2·dim doubles
/// (re, im, re, im, …), dim = 2^n, and `b`, `b0`, `b1` are bit positions counted
/// from the least significant bit (see bit_of() for the big-endian qubit mapping).
/// Rotations take c = cos(θ/2) and s = sin(θ/2), so callers compute each sin/cos
/// once and reuse it (forward pass, adjoint pass, inverse gates with s → -s).
/// Written in real arithmetic: std::complex multiplication without -ffast-math
/// goes through the NaN-checking __muldc3 call, far slower than these loops.
/// R_P(θ) = exp(-iθP/2) = c·I - i s·P; Rzz(θ) = exp(-iθ Z⊗Z/2).
/// Callers (Simulator, AdjointDifferentiator) validate qubits and sizes.

#include <cstdint>

namespace pqrl::learners::quantum::kernels {

/// k with a zero bit inserted at position b (enumerates the indices whose bit b is 0).
inline std::uint64_t insert_zero_bit(std::uint64_t k, unsigned b) noexcept {
  const std::uint64_t low = (std::uint64_t{1} << b) - 1;
  return ((k & ~low) << 1) | (k & low);
}

/// k with zero bits inserted at positions lo < hi.
inline std::uint64_t insert_two_zero_bits(std::uint64_t k, unsigned lo, unsigned hi) noexcept {
  return insert_zero_bit(insert_zero_bit(k, lo), hi);
}

/// Hadamard on bit b.
inline void h(double* a, std::uint64_t dim, unsigned b) noexcept {
  constexpr double r = 0.70710678118654752440;
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1], yr = q[0], yi = q[1];
    p[0] = r * (xr + yr);
    p[1] = r * (xi + yi);
    q[0] = r * (xr - yr);
    q[1] = r * (xi - yi);
  }
}

/// Pauli X on bit b.
inline void x(double* a, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1];
    p[0] = q[0];
    p[1] = q[1];
    q[0] = xr;
    q[1] = xi;
  }
}

/// Pauli Y on bit b: |0> -> i|1>, |1> -> -i|0>.
inline void y(double* a, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1], yr = q[0], yi = q[1];
    p[0] = yi;
    p[1] = -yr;
    q[0] = -xi;
    q[1] = xr;
  }
}

/// Pauli Z on bit b.
inline void z(double* a, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    double* q = a + 2 * (insert_zero_bit(k, b) | m);
    q[0] = -q[0];
    q[1] = -q[1];
  }
}

/// Rx(θ) = [[c, -is], [-is, c]] on bit b.
inline void rx(double* a, std::uint64_t dim, unsigned b, double c, double s) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1], yr = q[0], yi = q[1];
    p[0] = c * xr + s * yi;
    p[1] = c * xi - s * yr;
    q[0] = c * yr + s * xi;
    q[1] = c * yi - s * xr;
  }
}

/// Ry(θ) = [[c, -s], [s, c]] on bit b (real arithmetic).
inline void ry(double* a, std::uint64_t dim, unsigned b, double c, double s) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1], yr = q[0], yi = q[1];
    p[0] = c * xr - s * yr;
    p[1] = c * xi - s * yi;
    q[0] = s * xr + c * yr;
    q[1] = s * xi + c * yi;
  }
}

/// Rz(θ) = diag(c - is, c + is) on bit b.
inline void rz(double* a, std::uint64_t dim, unsigned b, double c, double s) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i = insert_zero_bit(k, b);
    double* p = a + 2 * i;
    double* q = a + 2 * (i | m);
    const double xr = p[0], xi = p[1], yr = q[0], yi = q[1];
    p[0] = c * xr + s * xi;
    p[1] = c * xi - s * xr;
    q[0] = c * yr - s * yi;
    q[1] = c * yi + s * yr;
  }
}

/// Controlled-Z on bits b0 != b1 (symmetric): negates the amplitudes with both bits set.
inline void cz(double* a, std::uint64_t dim, unsigned b0, unsigned b1) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t both = (std::uint64_t{1} << b0) | (std::uint64_t{1} << b1);
  for (std::uint64_t k = 0; k < dim / 4; ++k) {
    double* p = a + 2 * (insert_two_zero_bits(k, lo, hi) | both);
    p[0] = -p[0];
    p[1] = -p[1];
  }
}

/// CNOT with control bit bc and target bit bt (bc != bt).
inline void cnot(double* a, std::uint64_t dim, unsigned bc, unsigned bt) noexcept {
  const unsigned lo = bc < bt ? bc : bt, hi = bc < bt ? bt : bc;
  const std::uint64_t mc = std::uint64_t{1} << bc, mt = std::uint64_t{1} << bt;
  for (std::uint64_t k = 0; k < dim / 4; ++k) {
    const std::uint64_t i = insert_two_zero_bits(k, lo, hi) | mc;
    double* p = a + 2 * i;
    double* q = a + 2 * (i | mt);
    const double xr = p[0], xi = p[1];
    p[0] = q[0];
    p[1] = q[1];
    q[0] = xr;
    q[1] = xi;
  }
}

/// Rzz(θ) = exp(-iθ Z⊗Z/2) on bits b0 != b1: c - is on equal bits, c + is on different bits.
inline void rzz(double* a, std::uint64_t dim, unsigned b0, unsigned b1, double c, double s) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t m0 = std::uint64_t{1} << b0, m1 = std::uint64_t{1} << b1;
  for (std::uint64_t k = 0; k < dim / 4; ++k) {
    const std::uint64_t i = insert_two_zero_bits(k, lo, hi);
    double* e0 = a + 2 * i;
    double* e1 = a + 2 * (i | m0 | m1);
    double* o0 = a + 2 * (i | m0);
    double* o1 = a + 2 * (i | m1);
    double r = e0[0], im = e0[1];
    e0[0] = c * r + s * im;
    e0[1] = c * im - s * r;
    r = e1[0], im = e1[1];
    e1[0] = c * r + s * im;
    e1[1] = c * im - s * r;
    r = o0[0], im = o0[1];
    o0[0] = c * r - s * im;
    o0[1] = c * im + s * r;
    r = o1[0], im = o1[1];
    o1[0] = c * r - s * im;
    o1[1] = c * im + s * r;
  }
}

// ---- adjoint helpers: Im<l|P|p> for the generator P of a rotation ---------------

/// Im<l|X_b|p>.
inline double im_inner_x(const double* l, const double* p, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  double sum = 0.0;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i0 = 2 * insert_zero_bit(k, b), i1 = i0 + 2 * m;
    // conj(l0) p1 + conj(l1) p0
    sum += l[i0] * p[i1 + 1] - l[i0 + 1] * p[i1] + l[i1] * p[i0 + 1] - l[i1 + 1] * p[i0];
  }
  return sum;
}

/// Im<l|Y_b|p>.
inline double im_inner_y(const double* l, const double* p, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  double sum = 0.0;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i0 = 2 * insert_zero_bit(k, b), i1 = i0 + 2 * m;
    // <l|Y|p> = i Σ (conj(l1) p0 - conj(l0) p1); its imaginary part is the real part of the sum.
    sum += l[i1] * p[i0] + l[i1 + 1] * p[i0 + 1] - l[i0] * p[i1] - l[i0 + 1] * p[i1 + 1];
  }
  return sum;
}

/// Im<l|Z_b|p>.
inline double im_inner_z(const double* l, const double* p, std::uint64_t dim, unsigned b) noexcept {
  const std::uint64_t m = std::uint64_t{1} << b;
  double sum = 0.0;
  for (std::uint64_t k = 0; k < dim / 2; ++k) {
    const std::uint64_t i0 = 2 * insert_zero_bit(k, b), i1 = i0 + 2 * m;
    sum += (l[i0] * p[i0 + 1] - l[i0 + 1] * p[i0]) - (l[i1] * p[i1 + 1] - l[i1 + 1] * p[i1]);
  }
  return sum;
}

/// Im<l|Z_b0 Z_b1|p>.
inline double im_inner_zz(const double* l, const double* p, std::uint64_t dim, unsigned b0,
                          unsigned b1) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t m0 = std::uint64_t{1} << b0, m1 = std::uint64_t{1} << b1;
  double even = 0.0, odd = 0.0;
  for (std::uint64_t k = 0; k < dim / 4; ++k) {
    const std::uint64_t i = insert_two_zero_bits(k, lo, hi);
    const std::uint64_t e0 = 2 * i, e1 = 2 * (i | m0 | m1), o0 = 2 * (i | m0), o1 = 2 * (i | m1);
    even += (l[e0] * p[e0 + 1] - l[e0 + 1] * p[e0]) + (l[e1] * p[e1 + 1] - l[e1 + 1] * p[e1]);
    odd += (l[o0] * p[o0 + 1] - l[o0 + 1] * p[o0]) + (l[o1] * p[o1 + 1] - l[o1 + 1] * p[o1]);
  }
  return even - odd;
}

}  // namespace pqrl::learners::quantum::kernels
