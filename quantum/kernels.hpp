#pragma once
/// \file
/// Unchecked gate kernels on raw interleaved amplitudes: `a` points to 2·dim doubles
/// (re, im, re, im, …), 16-byte aligned (Eigen storage), dim = 2^n, and `b`, `lo`,
/// `hi` are bit positions counted from the least significant bit (see bit_of()
/// for the big-endian qubit mapping). Rotations take c = cos(θ/2), s = sin(θ/2),
/// so callers compute each sin/cos once and reuse it (forward pass, adjoint pass,
/// inverse gates with s → -s). R_P(θ) = exp(-iθP/2) = c·I - i s·P;
/// Rzz(θ) = exp(-iθ Z⊗Z/2).
///
/// Why this shape: one amplitude is one 2-lane vector (GCC/Clang vector
/// extension, SSE2 on x86-64, NEON on ARM), products by a real scalar and the
/// multiplication by -i (a lane swap and a sign) need no complex multiply, and
/// std::complex multiplication without -ffast-math would call the NaN-checking
/// __muldc3. Loops are blocked by the target bit so the inner loop is
/// contiguous. Lane-wise IEEE arithmetic with no contraction: results are the
/// same bit for bit as the scalar formulas.

#include <cmath>
#include <cstdint>

#include "pqrl/quantum/circuit.hpp"

namespace pqrl::quantum::kernels {

/// cos(θ/2) and sin(θ/2) from locals, so the compiler fuses them into one sincos call.
/// Every simulator binding angles calls this one, so all start from the same doubles.
inline void half_angle_cos_sin(double theta, double& c, double& s) noexcept {
  const double half = 0.5 * theta;
  const double cv = std::cos(half);
  const double sv = std::sin(half);
  c = cv;
  s = sv;
}

/// One amplitude (re, im) as a 2-lane vector.
typedef double v2d __attribute__((vector_size(16), may_alias));

/// (im, re): the lanes of x swapped.
inline v2d swap_lanes(v2d x) noexcept {
#if defined(__clang__)
  return __builtin_shufflevector(x, x, 1, 0);
#else
  typedef long long v2i __attribute__((vector_size(16)));
  return __builtin_shuffle(x, v2i{1, 0});
#endif
}

/// -i·x = (im, -re).
inline v2d minus_i(v2d x) noexcept { return swap_lanes(x) * v2d{1.0, -1.0}; }

/// s·(-i·x) as swap(x)·(s, -s): one product instead of two, the same bits.
inline v2d times_minus_i(v2d x, v2d s_minus_s) noexcept { return swap_lanes(x) * s_minus_s; }

/// Loads one amplitude.
inline v2d load(const double* p) noexcept { return *reinterpret_cast<const v2d*>(p); }
/// Stores one amplitude.
inline void store(double* p, v2d v) noexcept { *reinterpret_cast<v2d*>(p) = v; }

/// Calls f(p, q) for every pair of amplitude pointers differing in bit b (p has bit b = 0).
template <typename F>
inline void for_pairs(double* a, std::uint64_t dim, unsigned b, F&& f) noexcept {
  const std::uint64_t stride = std::uint64_t{1} << b;
  if (b == 0) {
    for (std::uint64_t i = 0; i < dim; i += 2) f(a + 2 * i, a + 2 * i + 2);
    return;
  }
  for (std::uint64_t base = 0; base < dim; base += 2 * stride) {
    double* p = a + 2 * base;
    double* q = p + 2 * stride;
    for (std::uint64_t j = 0; j < stride; ++j) f(p + 2 * j, q + 2 * j);
  }
}

/// Calls f(i) for every index i whose bits lo < hi are both 0.
template <typename F>
inline void for_quads(std::uint64_t dim, unsigned lo, unsigned hi, F&& f) noexcept {
  const std::uint64_t slo = std::uint64_t{1} << lo, shi = std::uint64_t{1} << hi;
  for (std::uint64_t h0 = 0; h0 < dim; h0 += 2 * shi)
    for (std::uint64_t l0 = h0; l0 < h0 + shi; l0 += 2 * slo)
      for (std::uint64_t j = l0; j < l0 + slo; ++j) f(j);
}

/// The `post` of the gate kernels below that does nothing (the plain gate). A kernel
/// calls post(p, q) on each pair of amplitudes it wrote (1-qubit gates: p has bit b =
/// 0) and post(x00, x0, x1, x01) on each quad (2-qubit gates: no bit set, bit b0 only,
/// bit b1 only, both), after its stores, so a caller can fuse a read or a diagonal
/// scaling into the gate's pass (the trajectory simulator's amplitude damping) without
/// a second copy of the gate's arithmetic.
struct NoPost {
  /// A pair of a 1-qubit gate: nothing.
  void operator()(double*, double*) const noexcept {}
  /// A quad of a 2-qubit gate: nothing.
  void operator()(double*, double*, double*, double*) const noexcept {}
};

/// Hadamard on bit b.
template <typename Post = NoPost>
inline void h(double* a, std::uint64_t dim, unsigned b, Post&& post = {}) noexcept {
  const v2d r = {0.70710678118654752440, 0.70710678118654752440};
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d x = load(p), y = load(q);
    store(p, r * (x + y));
    store(q, r * (x - y));
    post(p, q);
  });
}

/// Pauli X on bit b.
template <typename Post = NoPost>
inline void x(double* a, std::uint64_t dim, unsigned b, Post&& post = {}) noexcept {
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d t = load(p);
    store(p, load(q));
    store(q, t);
    post(p, q);
  });
}

/// Pauli Y on bit b: |0> -> i|1>, |1> -> -i|0>.
template <typename Post = NoPost>
inline void y(double* a, std::uint64_t dim, unsigned b, Post&& post = {}) noexcept {
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d x0 = load(p), x1 = load(q);
    store(p, minus_i(x1));
    store(q, -minus_i(x0));
    post(p, q);
  });
}

/// Pauli Z on bit b.
template <typename Post = NoPost>
inline void z(double* a, std::uint64_t dim, unsigned b, Post&& post = {}) noexcept {
  for_pairs(a, dim, b, [&](double* p, double* q) {
    store(q, -load(q));
    post(p, q);
  });
}

/// Rx(θ) = [[c, -is], [-is, c]] on bit b.
template <typename Post = NoPost>
inline void rx(double* a, std::uint64_t dim, unsigned b, double c, double s,
               Post&& post = {}) noexcept {
  const v2d sv = {s, -s};
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d x0 = load(p), x1 = load(q);
    store(p, c * x0 + times_minus_i(x1, sv));
    store(q, c * x1 + times_minus_i(x0, sv));
    post(p, q);
  });
}

/// Ry(θ) = [[c, -s], [s, c]] on bit b (real coefficients).
template <typename Post = NoPost>
inline void ry(double* a, std::uint64_t dim, unsigned b, double c, double s,
               Post&& post = {}) noexcept {
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d x0 = load(p), x1 = load(q);
    store(p, c * x0 - s * x1);
    store(q, s * x0 + c * x1);
    post(p, q);
  });
}

/// Rz(θ) = diag(c - is, c + is) on bit b.
template <typename Post = NoPost>
inline void rz(double* a, std::uint64_t dim, unsigned b, double c, double s,
               Post&& post = {}) noexcept {
  const v2d sv = {s, -s};
  for_pairs(a, dim, b, [&](double* p, double* q) {
    const v2d x0 = load(p), x1 = load(q);
    store(p, c * x0 + times_minus_i(x0, sv));
    store(q, c * x1 - times_minus_i(x1, sv));
    post(p, q);
  });
}

/// Ry(θ1) then Rz(θ2) on bit b in one pass (c1, s1 of Ry; c2, s2 of Rz): the same
/// operations per amplitude as ry() followed by rz(), so the same bits.
inline void ry_rz(double* a, std::uint64_t dim, unsigned b, double c1, double s1, double c2,
                  double s2) noexcept {
  const v2d sv = {s2, -s2};
  for_pairs(a, dim, b, [=](double* p, double* q) {
    const v2d x0 = load(p), x1 = load(q);
    const v2d t0 = c1 * x0 - s1 * x1, t1 = s1 * x0 + c1 * x1;
    store(p, c2 * t0 + times_minus_i(t0, sv));
    store(q, c2 * t1 - times_minus_i(t1, sv));
  });
}

/// Controlled-Z on bits b0 != b1 (symmetric): negates the amplitudes with both bits set.
template <typename Post = NoPost>
inline void cz(double* a, std::uint64_t dim, unsigned b0, unsigned b1, Post&& post = {}) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t m0 = std::uint64_t{1} << b0, m1 = std::uint64_t{1} << b1;
  for_quads(dim, lo, hi, [&](std::uint64_t i) {
    double* p = a + 2 * (i | m0 | m1);
    store(p, -load(p));
    post(a + 2 * i, a + 2 * (i | m0), a + 2 * (i | m1), p);
  });
}

/// CNOT with control bit bc and target bit bt (bc != bt).
template <typename Post = NoPost>
inline void cnot(double* a, std::uint64_t dim, unsigned bc, unsigned bt,
                 Post&& post = {}) noexcept {
  const unsigned lo = bc < bt ? bc : bt, hi = bc < bt ? bt : bc;
  const std::uint64_t mc = std::uint64_t{1} << bc, mt = std::uint64_t{1} << bt;
  for_quads(dim, lo, hi, [&](std::uint64_t i) {
    double* p = a + 2 * (i | mc);
    double* q = a + 2 * (i | mc | mt);
    const v2d t = load(p);
    store(p, load(q));
    store(q, t);
    post(a + 2 * i, p, a + 2 * (i | mt), q);
  });
}

/// Rzz(θ) = exp(-iθ Z⊗Z/2) on bits b0 != b1: c - is on equal bits, c + is on different bits.
template <typename Post = NoPost>
inline void rzz(double* a, std::uint64_t dim, unsigned b0, unsigned b1, double c, double s,
                Post&& post = {}) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t m0 = std::uint64_t{1} << b0, m1 = std::uint64_t{1} << b1;
  const v2d sv = {s, -s};
  for_quads(dim, lo, hi, [&](std::uint64_t i) {
    double* e0 = a + 2 * i;
    double* o0 = a + 2 * (i | m0);
    double* o1 = a + 2 * (i | m1);
    double* e1 = a + 2 * (i | m0 | m1);
    const v2d x00 = load(e0), x01 = load(o0), x10 = load(o1), x11 = load(e1);
    store(e0, c * x00 + times_minus_i(x00, sv));
    store(e1, c * x11 + times_minus_i(x11, sv));
    store(o0, c * x01 - times_minus_i(x01, sv));
    store(o1, c * x10 - times_minus_i(x10, sv));
    post(e0, o0, o1, e1);
  });
}

/// One gate of any kind on bits b0 (and b1 for two-qubit gates: control for cnot) of
/// a vector of dim amplitudes, then `post` on what it wrote (NoPost above): the one
/// dispatch that the simulator's op-by-op pass, the fusion's block matrices and the
/// noisy trajectories share, so all apply the same arithmetic.
template <typename Post = NoPost>
inline void apply_gate(double* a, std::uint64_t dim, Gate gate, unsigned b0, unsigned b1, double c,
                       double s, Post&& post = {}) noexcept {
  switch (gate) {
    case Gate::h:
      h(a, dim, b0, post);
      break;
    case Gate::x:
      x(a, dim, b0, post);
      break;
    case Gate::y:
      y(a, dim, b0, post);
      break;
    case Gate::z:
      z(a, dim, b0, post);
      break;
    case Gate::rx:
      rx(a, dim, b0, c, s, post);
      break;
    case Gate::ry:
      ry(a, dim, b0, c, s, post);
      break;
    case Gate::rz:
      rz(a, dim, b0, c, s, post);
      break;
    case Gate::cz:
      cz(a, dim, b0, b1, post);
      break;
    case Gate::cnot:
      cnot(a, dim, b0, b1, post);
      break;
    case Gate::rzz:
      rzz(a, dim, b0, b1, c, s, post);
      break;
  }
}

// ---- adjoint steps: derivative Im<l|P|p> and inverse gate on both vectors -------
// Each returns Im<l|P|p> for the generator P of the rotation (at the current
// position, i.e. after the gate) and then applies R(θ)† (s → -s) to p and l, in
// one pass over both vectors.

/// Im(conj(l)·p) = l.re·p.im - l.im·p.re.
inline double im_conj_dot(v2d l, v2d p) noexcept {
  const v2d t = l * minus_i(p);  // (l.re·p.im, -l.im·p.re)
  return t[0] + t[1];
}
/// Re(conj(l)·p) = l.re·p.re + l.im·p.im.
inline double re_conj_dot(v2d l, v2d p) noexcept {
  const v2d t = l * p;
  return t[0] + t[1];
}

/// Rx step: Im<l|X|p> = Im(conj(l0) p1 + conj(l1) p0).
inline double adjoint_rx(double* p, double* l, std::uint64_t dim, unsigned b, double c,
                         double s) noexcept {
  double d = 0.0;
  const std::uint64_t stride = std::uint64_t{1} << b;
  const v2d sv = {s, -s};
  for_pairs(p, dim, b, [&](double* p0, double* p1) {
    double* l0 = l + (p0 - p);
    double* l1 = l0 + 2 * stride;
    const v2d x0 = load(p0), x1 = load(p1), y0 = load(l0), y1 = load(l1);
    d += im_conj_dot(y0, x1) + im_conj_dot(y1, x0);
    store(p0, c * x0 - times_minus_i(x1, sv));
    store(p1, c * x1 - times_minus_i(x0, sv));
    store(l0, c * y0 - times_minus_i(y1, sv));
    store(l1, c * y1 - times_minus_i(y0, sv));
  });
  return d;
}

/// Ry step: Im<l|Y|p> = Re(conj(l1) p0 - conj(l0) p1).
inline double adjoint_ry(double* p, double* l, std::uint64_t dim, unsigned b, double c,
                         double s) noexcept {
  double d = 0.0;
  const std::uint64_t stride = std::uint64_t{1} << b;
  for_pairs(p, dim, b, [&](double* p0, double* p1) {
    double* l0 = l + (p0 - p);
    double* l1 = l0 + 2 * stride;
    const v2d x0 = load(p0), x1 = load(p1), y0 = load(l0), y1 = load(l1);
    d += re_conj_dot(y1, x0) - re_conj_dot(y0, x1);
    store(p0, c * x0 + s * x1);
    store(p1, c * x1 - s * x0);
    store(l0, c * y0 + s * y1);
    store(l1, c * y1 - s * y0);
  });
  return d;
}

/// Rz step: Im<l|Z|p> = Im(conj(l0) p0) - Im(conj(l1) p1).
inline double adjoint_rz(double* p, double* l, std::uint64_t dim, unsigned b, double c,
                         double s) noexcept {
  double d = 0.0;
  const v2d sv = {s, -s};
  const std::uint64_t stride = std::uint64_t{1} << b;
  for_pairs(p, dim, b, [&](double* p0, double* p1) {
    double* l0 = l + (p0 - p);
    double* l1 = l0 + 2 * stride;
    const v2d x0 = load(p0), x1 = load(p1), y0 = load(l0), y1 = load(l1);
    d += im_conj_dot(y0, x0) - im_conj_dot(y1, x1);
    store(p0, c * x0 - times_minus_i(x0, sv));
    store(p1, c * x1 + times_minus_i(x1, sv));
    store(l0, c * y0 - times_minus_i(y0, sv));
    store(l1, c * y1 + times_minus_i(y1, sv));
  });
  return d;
}

/// Adjoint step of a fused Ry(θ1)·Rz(θ2) pair (Rz applied last): the Rz step, then
/// the Ry step, pair by pair in one pass; same bits as adjoint_rz() then adjoint_ry().
/// Adds Im<l|Z|p> to d2 and Im<l|Y|p> (after un-applying Rz) to d1.
inline void adjoint_ry_rz(double* p, double* l, std::uint64_t dim, unsigned b, double c1, double s1,
                          double c2, double s2, double& d1, double& d2) noexcept {
  double sum1 = 0.0, sum2 = 0.0;
  const std::uint64_t stride = std::uint64_t{1} << b;
  const v2d sv = {s2, -s2};
  for_pairs(p, dim, b, [&](double* p0, double* p1) {
    double* l0 = l + (p0 - p);
    double* l1 = l0 + 2 * stride;
    v2d x0 = load(p0), x1 = load(p1), y0 = load(l0), y1 = load(l1);
    sum2 += im_conj_dot(y0, x0) - im_conj_dot(y1, x1);
    x0 = c2 * x0 - times_minus_i(x0, sv);
    x1 = c2 * x1 + times_minus_i(x1, sv);
    y0 = c2 * y0 - times_minus_i(y0, sv);
    y1 = c2 * y1 + times_minus_i(y1, sv);
    sum1 += re_conj_dot(y1, x0) - re_conj_dot(y0, x1);
    store(p0, c1 * x0 + s1 * x1);
    store(p1, c1 * x1 - s1 * x0);
    store(l0, c1 * y0 + s1 * y1);
    store(l1, c1 * y1 - s1 * y0);
  });
  d1 = sum1;
  d2 = sum2;
}

/// Rzz step: Im<l|Z⊗Z|p> = Σ_even Im(conj(l) p) - Σ_odd Im(conj(l) p).
inline double adjoint_rzz(double* p, double* l, std::uint64_t dim, unsigned b0, unsigned b1,
                          double c, double s) noexcept {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t mlo = std::uint64_t{1} << lo, mhi = std::uint64_t{1} << hi;
  double d = 0.0;
  const v2d sv = {s, -s};
  const auto even = [&](std::uint64_t i) {
    const v2d x = load(p + 2 * i), y = load(l + 2 * i);
    d += im_conj_dot(y, x);
    store(p + 2 * i, c * x - times_minus_i(x, sv));
    store(l + 2 * i, c * y - times_minus_i(y, sv));
  };
  const auto odd = [&](std::uint64_t i) {
    const v2d x = load(p + 2 * i), y = load(l + 2 * i);
    d -= im_conj_dot(y, x);
    store(p + 2 * i, c * x + times_minus_i(x, sv));
    store(l + 2 * i, c * y + times_minus_i(y, sv));
  };
  for_quads(dim, lo, hi, [&](std::uint64_t i) {
    even(i);
    odd(i | mlo);
    odd(i | mhi);
    even(i | mlo | mhi);
  });
  return d;
}

}  // namespace pqrl::quantum::kernels
