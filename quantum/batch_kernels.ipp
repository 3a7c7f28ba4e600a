// Batch gate kernels, included twice by batch.cpp: once for the baseline target and
// once under #pragma GCC target("avx2"). Each row of a block holds `w` lanes (one
// amplitude of w states); every formula is the per-component form of the kernels.hpp
// gate, in the same operation order (times_minus_i(x, (s, -s)) = (x.im·s, x.re·(-s)),
// and adding x.re·(-s) is subtracting x.re·s bit for bit), so the states match Simulator's.

typedef double vec __attribute__((vector_size(PQRL_BATCH_VECTOR_BYTES)));
constexpr std::size_t w = BatchSimulator::lanes;
constexpr std::size_t step = sizeof(vec) / sizeof(double);

inline vec ld(const double* p) {
  vec v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void st(double* p, vec v) { __builtin_memcpy(p, &v, sizeof v); }

// Calls f(i0, i1) for every pair of amplitude indices differing in bit b.
template <typename F>
inline void pairs(std::uint64_t dim, unsigned b, F&& f) {
  const std::uint64_t stride = std::uint64_t{1} << b;
  for (std::uint64_t base = 0; base < dim; base += 2 * stride)
    for (std::uint64_t j = base; j < base + stride; ++j) f(j, j + stride);
}

// Calls f(i) for every index i whose bits lo < hi are both 0.
template <typename F>
inline void quads(std::uint64_t dim, unsigned lo, unsigned hi, F&& f) {
  const std::uint64_t slo = std::uint64_t{1} << lo, shi = std::uint64_t{1} << hi;
  for (std::uint64_t h0 = 0; h0 < dim; h0 += 2 * shi)
    for (std::uint64_t l0 = h0; l0 < h0 + shi; l0 += 2 * slo)
      for (std::uint64_t j = l0; j < l0 + slo; ++j) f(j);
}

// Phase c - is: re' = c·re + im·s, im' = c·im - re·s; phase c + is: the signs flipped.
inline void phase_minus(double* re, double* im, const double* c, const double* s) {
  for (std::size_t l = 0; l < w; l += step) {
    const vec xr = ld(re + l), xi = ld(im + l), cv = ld(c + l), sv = ld(s + l);
    st(re + l, cv * xr + xi * sv);
    st(im + l, cv * xi - xr * sv);
  }
}
inline void phase_plus(double* re, double* im, const double* c, const double* s) {
  for (std::size_t l = 0; l < w; l += step) {
    const vec xr = ld(re + l), xi = ld(im + l), cv = ld(c + l), sv = ld(s + l);
    st(re + l, cv * xr - xi * sv);
    st(im + l, cv * xi + xr * sv);
  }
}

inline void swap_rows(double* a, double* b) {
  for (std::size_t l = 0; l < w; l += step) {
    const vec t = ld(a + l);
    st(a + l, ld(b + l));
    st(b + l, t);
  }
}

inline void negate_row(double* a) {
  for (std::size_t l = 0; l < w; l += step) st(a + l, -ld(a + l));
}

void apply(const Op& op, int n, std::uint64_t dim, double* re, double* im, const double* c,
           const double* s) {
  const unsigned b0 = bit_of(n, op.qubit0);
  const auto at = [](std::uint64_t i) { return i * w; };
  switch (op.gate) {
    case Gate::h: {
      const vec r = vec{} + 0.70710678118654752440;
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        double *pr = re + at(i), *pi = im + at(i), *qr = re + at(j), *qi = im + at(j);
        for (std::size_t l = 0; l < w; l += step) {
          const vec xr = ld(pr + l), xi = ld(pi + l), yr = ld(qr + l), yi = ld(qi + l);
          st(pr + l, r * (xr + yr));
          st(pi + l, r * (xi + yi));
          st(qr + l, r * (xr - yr));
          st(qi + l, r * (xi - yi));
        }
      });
      break;
    }
    case Gate::x:
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        swap_rows(re + at(i), re + at(j));
        swap_rows(im + at(i), im + at(j));
      });
      break;
    case Gate::cnot: {
      const unsigned bt = bit_of(n, op.qubit1);
      const std::uint64_t mc = std::uint64_t{1} << b0, mt = std::uint64_t{1} << bt;
      quads(dim, b0 < bt ? b0 : bt, b0 < bt ? bt : b0, [&](std::uint64_t i) {
        swap_rows(re + at(i | mc), re + at(i | mc | mt));
        swap_rows(im + at(i | mc), im + at(i | mc | mt));
      });
      break;
    }
    case Gate::y:  // p' = -i·x1 = (x1.im, -x1.re); q' = -(-i·x0) = (-x0.im, x0.re)
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        double *pr = re + at(i), *pi = im + at(i), *qr = re + at(j), *qi = im + at(j);
        for (std::size_t l = 0; l < w; l += step) {
          const vec x0r = ld(pr + l), x0i = ld(pi + l), x1r = ld(qr + l), x1i = ld(qi + l);
          st(pr + l, x1i);
          st(pi + l, -x1r);
          st(qr + l, -x0i);
          st(qi + l, x0r);
        }
      });
      break;
    case Gate::z:
      pairs(dim, b0, [&](std::uint64_t, std::uint64_t j) {
        negate_row(re + at(j));
        negate_row(im + at(j));
      });
      break;
    case Gate::rx:
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        double *pr = re + at(i), *pi = im + at(i), *qr = re + at(j), *qi = im + at(j);
        for (std::size_t l = 0; l < w; l += step) {
          const vec x0r = ld(pr + l), x0i = ld(pi + l), x1r = ld(qr + l), x1i = ld(qi + l);
          const vec cv = ld(c + l), sv = ld(s + l);
          st(pr + l, cv * x0r + x1i * sv);
          st(pi + l, cv * x0i - x1r * sv);
          st(qr + l, cv * x1r + x0i * sv);
          st(qi + l, cv * x1i - x0r * sv);
        }
      });
      break;
    case Gate::ry:
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        double *pr = re + at(i), *pi = im + at(i), *qr = re + at(j), *qi = im + at(j);
        for (std::size_t l = 0; l < w; l += step) {
          const vec x0r = ld(pr + l), x0i = ld(pi + l), x1r = ld(qr + l), x1i = ld(qi + l);
          const vec cv = ld(c + l), sv = ld(s + l);
          st(pr + l, cv * x0r - sv * x1r);
          st(pi + l, cv * x0i - sv * x1i);
          st(qr + l, sv * x0r + cv * x1r);
          st(qi + l, sv * x0i + cv * x1i);
        }
      });
      break;
    case Gate::rz:
      pairs(dim, b0, [&](std::uint64_t i, std::uint64_t j) {
        phase_minus(re + at(i), im + at(i), c, s);
        phase_plus(re + at(j), im + at(j), c, s);
      });
      break;
    case Gate::cz: {
      const unsigned b1 = bit_of(n, op.qubit1);
      const std::uint64_t both = (std::uint64_t{1} << b0) | (std::uint64_t{1} << b1);
      quads(dim, b0 < b1 ? b0 : b1, b0 < b1 ? b1 : b0, [&](std::uint64_t i) {
        negate_row(re + at(i | both));
        negate_row(im + at(i | both));
      });
      break;
    }
    case Gate::rzz: {
      const unsigned b1 = bit_of(n, op.qubit1);
      const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
      const std::uint64_t mlo = std::uint64_t{1} << lo, mhi = std::uint64_t{1} << hi;
      quads(dim, lo, hi, [&](std::uint64_t i) {
        phase_minus(re + at(i), im + at(i), c, s);
        phase_minus(re + at(i | mlo | mhi), im + at(i | mlo | mhi), c, s);
        phase_plus(re + at(i | mlo), im + at(i | mlo), c, s);
        phase_plus(re + at(i | mhi), im + at(i | mhi), c, s);
      });
      break;
    }
  }
}

// Ry(c1, s1) then Rz(c2, s2) on bit b in one pass: ry's formulas, then rz's, per pair.
void ry_rz(std::uint64_t dim, unsigned b, double* re, double* im, const double* c1,
           const double* s1, const double* c2, const double* s2) {
  pairs(dim, b, [&](std::uint64_t i, std::uint64_t j) {
    double *pr = re + i * w, *pi = im + i * w, *qr = re + j * w, *qi = im + j * w;
    for (std::size_t l = 0; l < w; l += step) {
      const vec x0r = ld(pr + l), x0i = ld(pi + l), x1r = ld(qr + l), x1i = ld(qi + l);
      const vec cv = ld(c1 + l), sv = ld(s1 + l), cz = ld(c2 + l), sz = ld(s2 + l);
      const vec t0r = cv * x0r - sv * x1r, t0i = cv * x0i - sv * x1i;
      const vec t1r = sv * x0r + cv * x1r, t1i = sv * x0i + cv * x1i;
      st(pr + l, cz * t0r + t0i * sz);
      st(pi + l, cz * t0i - t0r * sz);
      st(qr + l, cz * t1r - t1i * sz);
      st(qi + l, cz * t1i + t1r * sz);
    }
  });
}

// Every op of `ops` on one block of states (a Ry followed by an Rz on its qubit in one pass).
void apply_all(const std::vector<Op>& ops, int n, std::uint64_t dim, double* re, double* im,
               const double* lane_cos, const double* lane_sin) {
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (k + 1 < ops.size() && ops[k].gate == Gate::ry && ops[k + 1].gate == Gate::rz &&
        ops[k].qubit0 == ops[k + 1].qubit0) {
      ry_rz(dim, bit_of(n, ops[k].qubit0), re, im, lane_cos + k * w, lane_sin + k * w,
            lane_cos + (k + 1) * w, lane_sin + (k + 1) * w);
      ++k;
      continue;
    }
    apply(ops[k], n, dim, re, im, lane_cos + k * w, lane_sin + k * w);
  }
}

// ---- the adjoint walk (AdjointDifferentiator's, lane by lane) ----------------------
// Each step adds Im<λ|P|φ> to the lane accumulators `d`, pair by pair in the order of
// kernels::adjoint_*, then un-applies the rotation (s → -s) on φ and λ. The formulas are
// the per-component forms of those kernels: im_conj_dot(l, p) = l.re·p.im - l.im·p.re,
// re_conj_dot(l, p) = l.re·p.re + l.im·p.im, and c·x ∓ times_minus_i(y, (s, -s)) =
// (c·x.re ∓ y.im·s, c·x.im ± y.re·s) (subtracting y.re·(-s) is adding y.re·s bit for bit).

inline vec imdot(vec yr, vec yi, vec xr, vec xi) { return yr * xi - yi * xr; }
inline vec redot(vec yr, vec yi, vec xr, vec xi) { return yr * xr + yi * xi; }

void adjoint_rx(std::uint64_t dim, unsigned b, double* pr, double* pi, double* lr, double* li,
                const double* c, const double* s, double* d) {
  pairs(dim, b, [&](std::uint64_t i, std::uint64_t j) {
    const std::size_t u = i * w, v = j * w;
    for (std::size_t l = 0; l < w; l += step) {
      const vec x0r = ld(pr + u + l), x0i = ld(pi + u + l), x1r = ld(pr + v + l),
                x1i = ld(pi + v + l);
      const vec y0r = ld(lr + u + l), y0i = ld(li + u + l), y1r = ld(lr + v + l),
                y1i = ld(li + v + l);
      const vec cv = ld(c + l), sv = ld(s + l);
      st(d + l, ld(d + l) + (imdot(y0r, y0i, x1r, x1i) + imdot(y1r, y1i, x0r, x0i)));
      st(pr + u + l, cv * x0r - x1i * sv);
      st(pi + u + l, cv * x0i + x1r * sv);
      st(pr + v + l, cv * x1r - x0i * sv);
      st(pi + v + l, cv * x1i + x0r * sv);
      st(lr + u + l, cv * y0r - y1i * sv);
      st(li + u + l, cv * y0i + y1r * sv);
      st(lr + v + l, cv * y1r - y0i * sv);
      st(li + v + l, cv * y1i + y0r * sv);
    }
  });
}

void adjoint_ry(std::uint64_t dim, unsigned b, double* pr, double* pi, double* lr, double* li,
                const double* c, const double* s, double* d) {
  pairs(dim, b, [&](std::uint64_t i, std::uint64_t j) {
    const std::size_t u = i * w, v = j * w;
    for (std::size_t l = 0; l < w; l += step) {
      const vec x0r = ld(pr + u + l), x0i = ld(pi + u + l), x1r = ld(pr + v + l),
                x1i = ld(pi + v + l);
      const vec y0r = ld(lr + u + l), y0i = ld(li + u + l), y1r = ld(lr + v + l),
                y1i = ld(li + v + l);
      const vec cv = ld(c + l), sv = ld(s + l);
      st(d + l, ld(d + l) + (redot(y1r, y1i, x0r, x0i) - redot(y0r, y0i, x1r, x1i)));
      st(pr + u + l, cv * x0r + sv * x1r);
      st(pi + u + l, cv * x0i + sv * x1i);
      st(pr + v + l, cv * x1r - sv * x0r);
      st(pi + v + l, cv * x1i - sv * x0i);
      st(lr + u + l, cv * y0r + sv * y1r);
      st(li + u + l, cv * y0i + sv * y1i);
      st(lr + v + l, cv * y1r - sv * y0r);
      st(li + v + l, cv * y1i - sv * y0i);
    }
  });
}

// Un-applies Rz (c, s) on one row pair of a plane pair: the 0 row by c + is, the 1 row
// by c - is (kernels::adjoint_rz's stores).
inline void unrz(vec& x0r, vec& x0i, vec& x1r, vec& x1i, vec cv, vec sv) {
  const vec a0r = cv * x0r - x0i * sv, a0i = cv * x0i + x0r * sv;
  const vec a1r = cv * x1r + x1i * sv, a1i = cv * x1i - x1r * sv;
  x0r = a0r;
  x0i = a0i;
  x1r = a1r;
  x1i = a1i;
}

void adjoint_rz(std::uint64_t dim, unsigned b, double* pr, double* pi, double* lr, double* li,
                const double* c, const double* s, double* d) {
  pairs(dim, b, [&](std::uint64_t i, std::uint64_t j) {
    const std::size_t u = i * w, v = j * w;
    for (std::size_t l = 0; l < w; l += step) {
      vec x0r = ld(pr + u + l), x0i = ld(pi + u + l), x1r = ld(pr + v + l), x1i = ld(pi + v + l);
      vec y0r = ld(lr + u + l), y0i = ld(li + u + l), y1r = ld(lr + v + l), y1i = ld(li + v + l);
      const vec cv = ld(c + l), sv = ld(s + l);
      st(d + l, ld(d + l) + (imdot(y0r, y0i, x0r, x0i) - imdot(y1r, y1i, x1r, x1i)));
      unrz(x0r, x0i, x1r, x1i, cv, sv);
      unrz(y0r, y0i, y1r, y1i, cv, sv);
      st(pr + u + l, x0r);
      st(pi + u + l, x0i);
      st(pr + v + l, x1r);
      st(pi + v + l, x1i);
      st(lr + u + l, y0r);
      st(li + u + l, y0i);
      st(lr + v + l, y1r);
      st(li + v + l, y1i);
    }
  });
}

// A fused Ry (c1, s1; derivative d1) · Rz (c2, s2; d2) pair: kernels::adjoint_ry_rz.
void adjoint_ry_rz(std::uint64_t dim, unsigned b, double* pr, double* pi, double* lr, double* li,
                   const double* c1, const double* s1, const double* c2, const double* s2,
                   double* d1, double* d2) {
  pairs(dim, b, [&](std::uint64_t i, std::uint64_t j) {
    const std::size_t u = i * w, v = j * w;
    for (std::size_t l = 0; l < w; l += step) {
      vec x0r = ld(pr + u + l), x0i = ld(pi + u + l), x1r = ld(pr + v + l), x1i = ld(pi + v + l);
      vec y0r = ld(lr + u + l), y0i = ld(li + u + l), y1r = ld(lr + v + l), y1i = ld(li + v + l);
      st(d2 + l, ld(d2 + l) + (imdot(y0r, y0i, x0r, x0i) - imdot(y1r, y1i, x1r, x1i)));
      const vec cz = ld(c2 + l), sz = ld(s2 + l);
      unrz(x0r, x0i, x1r, x1i, cz, sz);
      unrz(y0r, y0i, y1r, y1i, cz, sz);
      st(d1 + l, ld(d1 + l) + (redot(y1r, y1i, x0r, x0i) - redot(y0r, y0i, x1r, x1i)));
      const vec cv = ld(c1 + l), sv = ld(s1 + l);
      st(pr + u + l, cv * x0r + sv * x1r);
      st(pi + u + l, cv * x0i + sv * x1i);
      st(pr + v + l, cv * x1r - sv * x0r);
      st(pi + v + l, cv * x1i - sv * x0i);
      st(lr + u + l, cv * y0r + sv * y1r);
      st(li + u + l, cv * y0i + sv * y1i);
      st(lr + v + l, cv * y1r - sv * y0r);
      st(li + v + l, cv * y1i - sv * y0i);
    }
  });
}

// Rzz step on one row of φ and λ: even = bits equal (add, un-apply c - is), else odd.
inline void rzz_row(double* pr, double* pi, double* lr, double* li, const double* c,
                    const double* s, double* d, bool even) {
  for (std::size_t l = 0; l < w; l += step) {
    const vec xr = ld(pr + l), xi = ld(pi + l), yr = ld(lr + l), yi = ld(li + l);
    const vec cv = ld(c + l), sv = ld(s + l);
    const vec t = imdot(yr, yi, xr, xi);
    if (even) {
      st(d + l, ld(d + l) + t);
      st(pr + l, cv * xr - xi * sv);
      st(pi + l, cv * xi + xr * sv);
      st(lr + l, cv * yr - yi * sv);
      st(li + l, cv * yi + yr * sv);
    } else {
      st(d + l, ld(d + l) - t);
      st(pr + l, cv * xr + xi * sv);
      st(pi + l, cv * xi - xr * sv);
      st(lr + l, cv * yr + yi * sv);
      st(li + l, cv * yi - yr * sv);
    }
  }
}

void adjoint_rzz(std::uint64_t dim, unsigned b0, unsigned b1, double* pr, double* pi, double* lr,
                 double* li, const double* c, const double* s, double* d) {
  const unsigned lo = b0 < b1 ? b0 : b1, hi = b0 < b1 ? b1 : b0;
  const std::uint64_t mlo = std::uint64_t{1} << lo, mhi = std::uint64_t{1} << hi;
  const auto row = [&](std::uint64_t i, bool even) {
    rzz_row(pr + i * w, pi + i * w, lr + i * w, li + i * w, c, s, d, even);
  };
  quads(dim, lo, hi, [&](std::uint64_t i) {
    row(i, true);
    row(i | mlo, false);
    row(i | mhi, false);
    row(i | mlo | mhi, true);
  });
}

// The backward walk of one block, as AdjointDifferentiator::walk on an op-by-op
// Simulator: from the last step down to the one holding the first trainable op, each
// trainable op writes its angle derivative lane by lane into d[k·w …] (zeroed first),
// each fixed op is un-applied on φ and λ by the forward kernel with s → -s.
void backward_all(const std::vector<Op>& ops,
                  const std::vector<std::pair<std::uint32_t, bool>>& steps, int n,
                  std::uint64_t dim, double* pr, double* pi, double* lr, double* li,
                  const double* lane_cos, const double* lane_sin, double* d) {
  const auto trainable = [&](std::size_t k) {
    const AngleSource src = ops[k].angle.source;
    return src == AngleSource::parameter || src == AngleSource::scaled_input;
  };
  std::size_t first_step = steps.size();
  for (std::size_t j = 0; j < steps.size() && first_step == steps.size(); ++j) {
    if (trainable(steps[j].first) || (steps[j].second && trainable(steps[j].first + 1)))
      first_step = j;
  }
  const auto step_back = [&](std::size_t k) {
    const Op& op = ops[k];
    const double* c = lane_cos + k * w;
    const double* s = lane_sin + k * w;
    if (!trainable(k)) {
      double minus_s[w];
      for (std::size_t l = 0; l < w; ++l) minus_s[l] = -s[l];
      apply(op, n, dim, pr, pi, c, minus_s);
      apply(op, n, dim, lr, li, c, minus_s);
      return;
    }
    const unsigned b0 = bit_of(n, op.qubit0);
    double* dk = d + k * w;
    std::fill(dk, dk + w, 0.0);
    switch (op.gate) {
      case Gate::rx:
        adjoint_rx(dim, b0, pr, pi, lr, li, c, s, dk);
        break;
      case Gate::ry:
        adjoint_ry(dim, b0, pr, pi, lr, li, c, s, dk);
        break;
      case Gate::rz:
        adjoint_rz(dim, b0, pr, pi, lr, li, c, s, dk);
        break;
      case Gate::rzz:
        adjoint_rzz(dim, b0, bit_of(n, op.qubit1), pr, pi, lr, li, c, s, dk);
        break;
      default:
        break;
    }
  };
  for (std::size_t j = steps.size(); j-- > first_step;) {
    const std::size_t k = steps[j].first;
    if (steps[j].second && trainable(k) && trainable(k + 1)) {
      double* d1 = d + k * w;
      double* d2 = d + (k + 1) * w;
      std::fill(d1, d1 + w, 0.0);
      std::fill(d2, d2 + w, 0.0);
      adjoint_ry_rz(dim, bit_of(n, ops[k].qubit0), pr, pi, lr, li, lane_cos + k * w,
                    lane_sin + k * w, lane_cos + (k + 1) * w, lane_sin + (k + 1) * w, d1, d2);
    } else {
      if (steps[j].second) step_back(k + 1);
      step_back(k);
    }
  }
}
