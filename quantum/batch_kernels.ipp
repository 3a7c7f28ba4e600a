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
