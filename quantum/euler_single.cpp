// The Euler forward pass in single precision: the plan, chunks and slices of
// euler_fusion.cpp on complex<float> amplitudes, from the double tables rounded once.
// Only the kernels differ: an AVX2 register holds 4 amplitudes (the diagonal passes read
// 4 contiguous amplitudes, a real block's tile pairs become tile quadruples over the two
// lowest bits outside the block), and the portable kernels are the double ones in float.
#include <algorithm>
#include <cstring>

#include "pqrl/core/parallel.hpp"
#include "pqrl/quantum/euler_fusion.hpp"
#include "pqrl/quantum/fused_kernels.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

namespace {

using detail::contains;
using detail::gather;
using detail::insert_zeros;
using detail::spread;

// ---- portable kernels --------------------------------------------------------------------

template <int K>
void real_portable_single(float* a, const std::uint64_t* off, const float* m, const unsigned* zeros,
                          std::uint64_t t0, std::uint64_t t1) noexcept {
  constexpr int d = 1 << K;
  for (std::uint64_t t = t0; t < t1; ++t) {
    const std::uint64_t base = insert_zeros(t, zeros, K);
    float xr[d], xi[d];
    for (int c = 0; c < d; ++c) {
      xr[c] = a[2 * (base + off[c])];
      xi[c] = a[2 * (base + off[c]) + 1];
    }
    for (int r = 0; r < d; ++r) {
      float yr = 0.0f, yi = 0.0f;
      for (int c = 0; c < d; ++c) {
        yr += m[r * d + c] * xr[c];
        yi += m[r * d + c] * xi[c];
      }
      a[2 * (base + off[r])] = yr;
      a[2 * (base + off[r]) + 1] = yi;
    }
  }
}

template <bool Write>
void diagonal_portable_single(float* a, unsigned low_bits, const float* high, const float* low,
                              const std::vector<unsigned>& cross, std::uint64_t h0,
                              std::uint64_t h1) noexcept {
  const std::uint64_t width = std::uint64_t{1} << low_bits;
  for (std::uint64_t h = h0; h < h1; ++h) {
    const float tr = high[2 * h], ti = high[2 * h + 1];
    const float* row = low + 2 * width * gather(h << low_bits, cross);
    float* p = a + 2 * (h << low_bits);
    for (std::uint64_t l = 0; l < width; ++l) {
      const float dr = tr * row[2 * l] - ti * row[2 * l + 1];
      const float di = tr * row[2 * l + 1] + ti * row[2 * l];
      if constexpr (Write) {
        p[2 * l] = dr;
        p[2 * l + 1] = di;
      } else {
        const float xr = p[2 * l], xi = p[2 * l + 1];
        p[2 * l] = xr * dr - xi * di;
        p[2 * l + 1] = xr * di + xi * dr;
      }
    }
  }
}

// cnot (control bit c, target bit t): the only two-qubit gate that is neither diagonal nor
// part of a run, so it stays its own pass (as in double).
void cnot_single(float* a, std::uint64_t dim, unsigned c, unsigned t) noexcept {
  const std::uint64_t cm = std::uint64_t{1} << c, tm = std::uint64_t{1} << t;
  for (std::uint64_t i = 0; i < dim; ++i) {
    if ((i & cm) && !(i & tm)) {
      std::swap(a[2 * i], a[2 * (i | tm)]);
      std::swap(a[2 * i + 1], a[2 * (i | tm) + 1]);
    }
  }
}

#ifdef PQRL_FUSED_AVX2
// ---- AVX2 kernels: 4 complex floats per register ------------------------------------------

/// (a·b) for four complex floats per register.
__attribute__((target("avx2,fma"))) inline __m256 cmul_ps(__m256 a, __m256 b) noexcept {
  return _mm256_fmaddsub_ps(_mm256_moveldup_ps(a), b,
                            _mm256_mul_ps(_mm256_movehdup_ps(a), _mm256_permute_ps(b, 0xB1)));
}

/// One complex float (8 bytes) into the low half of a register.
__attribute__((target("avx2,fma"))) inline __m128 load1(const float* p) noexcept {
  return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}

template <bool Write>
__attribute__((target("avx2,fma"))) void diagonal_avx2_single(float* a, unsigned low_bits,
                                                              const float* high, const float* low,
                                                              const std::vector<unsigned>& cross,
                                                              std::uint64_t h0,
                                                              std::uint64_t h1) noexcept {
  const std::uint64_t width = std::uint64_t{1} << low_bits;  // ≥ 4 (see run_diagonal_single)
  for (std::uint64_t h = h0; h < h1; ++h) {
    const __m256 t = _mm256_castpd_ps(_mm256_broadcastsd_pd(_mm_castps_pd(load1(high + 2 * h))));
    const float* row = low + 2 * width * gather(h << low_bits, cross);
    float* p = a + 2 * (h << low_bits);
    for (std::uint64_t l = 0; l < width; l += 4) {
      const __m256 dl = cmul_ps(t, _mm256_loadu_ps(row + 2 * l));
      if constexpr (Write) {
        _mm256_storeu_ps(p + 2 * l, dl);
      } else {
        _mm256_storeu_ps(p + 2 * l, cmul_ps(_mm256_loadu_ps(p + 2 * l), dl));
      }
    }
  }
}

// Four tiles per register: the tiles at base, base + p1, base + p2, base + p1 + p2 (p1 <
// p2 the two lowest bits outside the block). Mode 1: p1 = 1, p2 = 2 (one 32-byte load);
// mode 2: p1 = 1 (two 16-byte loads); mode 3: four 8-byte loads. Each local bit j rotates
// the register pairs (x_r, x_{r+2^j}) by (c_j, s_j) in place, as product_avx2 in double.
template <int Mode>
__attribute__((target("avx2,fma"))) inline __m256 load4(const float* p, std::uint64_t p1,
                                                        std::uint64_t p2) noexcept {
  if constexpr (Mode == 1) {
    return _mm256_loadu_ps(p);
  } else if constexpr (Mode == 2) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p)), _mm_loadu_ps(p + 2 * p2),
                                1);
  } else {
    const __m128 lo = _mm_loadh_pi(load1(p), reinterpret_cast<const __m64*>(p + 2 * p1));
    const __m128 hi =
        _mm_loadh_pi(load1(p + 2 * p2), reinterpret_cast<const __m64*>(p + 2 * (p1 + p2)));
    return _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1);
  }
}
template <int Mode>
__attribute__((target("avx2,fma"))) inline void store4(float* p, std::uint64_t p1, std::uint64_t p2,
                                                       __m256 y) noexcept {
  if constexpr (Mode == 1) {
    _mm256_storeu_ps(p, y);
  } else if constexpr (Mode == 2) {
    _mm_storeu_ps(p, _mm256_castps256_ps128(y));
    _mm_storeu_ps(p + 2 * p2, _mm256_extractf128_ps(y, 1));
  } else {
    const __m128 lo = _mm256_castps256_ps128(y), hi = _mm256_extractf128_ps(y, 1);
    _mm_storel_pi(reinterpret_cast<__m64*>(p), lo);
    _mm_storeh_pi(reinterpret_cast<__m64*>(p + 2 * p1), lo);
    _mm_storel_pi(reinterpret_cast<__m64*>(p + 2 * p2), hi);
    _mm_storeh_pi(reinterpret_cast<__m64*>(p + 2 * (p1 + p2)), hi);
  }
}

template <int K, int Mode>
__attribute__((target("avx2,fma"))) void product_avx2_single(float* a, const std::uint64_t* off,
                                                             std::uint64_t p1, std::uint64_t p2,
                                                             const float* cs, const unsigned* zeros,
                                                             std::uint64_t t0,
                                                             std::uint64_t t1) noexcept {
  constexpr int d = 1 << K;
  __m256 c[K], s[K];
  for (int j = 0; j < K; ++j) {
    c[j] = _mm256_set1_ps(cs[2 * j]);
    s[j] = _mm256_set1_ps(cs[2 * j + 1]);
  }
  for (std::uint64_t t = t0; t < t1; ++t) {
    const std::uint64_t base = insert_zeros(t, zeros, K + 2);
    __m256 x[d];
    for (int r = 0; r < d; ++r) x[r] = load4<Mode>(a + 2 * (base + off[r]), p1, p2);
    for (int j = 0; j < K; ++j) {
      for (int r = 0; r < d; ++r) {
        if (r & (1 << j)) continue;
        const __m256 x0 = x[r], x1 = x[r | (1 << j)];
        x[r] = _mm256_fnmadd_ps(s[j], x1, _mm256_mul_ps(c[j], x0));
        x[r | (1 << j)] = _mm256_fmadd_ps(s[j], x0, _mm256_mul_ps(c[j], x1));
      }
    }
    for (int r = 0; r < d; ++r) store4<Mode>(a + 2 * (base + off[r]), p1, p2, x[r]);
  }
}

template <int K>
void product_single(int mode, float* a, const std::uint64_t* off, std::uint64_t p1,
                    std::uint64_t p2, const float* cs, const unsigned* zeros, std::uint64_t t0,
                    std::uint64_t t1) noexcept {
  switch (mode) {
    case 1:
      product_avx2_single<K, 1>(a, off, p1, p2, cs, zeros, t0, t1);
      break;
    case 2:
      product_avx2_single<K, 2>(a, off, p1, p2, cs, zeros, t0, t1);
      break;
    default:
      product_avx2_single<K, 3>(a, off, p1, p2, cs, zeros, t0, t1);
      break;
  }
}
#endif

}  // namespace

// ---- the plan: layouts per pass, in the same groups as the double pass ----------------------

// A real block's tiles for 4 amplitudes per register: its bits plus the two lowest other
// bits, when both exist below `limit` (the chunk a chunked group works in); else the
// portable layout over the block's bits alone (inside the chunk by plan_groups()).
EulerProgram::SingleLayout EulerProgram::single_layout(const std::vector<unsigned>& bits,
                                                       unsigned dim_bits, unsigned limit) const {
  SingleLayout l;
  const std::size_t d = std::size_t{1} << bits.size();
  for (std::size_t r = 0; r < d; ++r) {
    std::uint64_t o = 0;
    for (std::size_t j = 0; j < bits.size(); ++j)
      o |= static_cast<std::uint64_t>((r >> j) & 1) << bits[j];
    l.off.push_back(o);
  }
  l.zeros = bits;
  if (avx2_ && bits.size() + 2 <= dim_bits) {
    unsigned f1 = 0;
    while (contains(bits, f1)) ++f1;
    unsigned f2 = f1 + 1;
    while (contains(bits, f2)) ++f2;
    if (f2 < limit) {
      detail::add_bit(l.zeros, f1);
      detail::add_bit(l.zeros, f2);
      l.p1 = std::uint64_t{1} << f1;
      l.p2 = std::uint64_t{1} << f2;
      l.mode = f1 == 0 ? (f2 == 1 ? 1 : 2) : 3;
    }
  }
  l.tiles = (std::uint64_t{1} << dim_bits) >> l.zeros.size();
  return l;
}

void EulerProgram::plan_single() {
  const auto n = static_cast<unsigned>(num_qubits_);
  single_layouts_.assign(passes_.size(), SingleLayout{});
  single_gathered_.assign(groups_.size(), {});
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const Group& g = groups_[gi];
    for (std::size_t j = 0; j < g.passes.size(); ++j) {
      const std::size_t pi = g.passes[j];
      if (passes_[pi].kind != Pass::Kind::real) continue;
      switch (g.kind) {
        case Group::Kind::single:
          single_layouts_[pi] = single_layout(passes_[pi].bits, n, n);
          break;
        case Group::Kind::chunked:
          single_layouts_[pi] = single_layout(passes_[pi].bits, n, chunk_bits_);
          break;
        case Group::Kind::gathered: {
          const auto local = static_cast<unsigned>(g.bits.size());
          // The block's bits in the buffer's local numbering, as plan_groups() made them.
          std::vector<unsigned> bits;
          for (const unsigned b : passes_[pi].bits)
            bits.push_back(
                static_cast<unsigned>(std::find(g.bits.begin(), g.bits.end(), b) - g.bits.begin()));
          single_gathered_[gi].push_back(single_layout(bits, local, local));
          break;
        }
      }
    }
  }
  single_tables_.assign(tables_.size(), 0.0f);
  single_matrices_.assign(matrices_.size(), 0.0f);
  single_buffers_.assign(buffers_.size(), 0.0f);
}

void EulerProgram::prepare_single(const Circuit& circuit, std::span<const double> cos_half,
                                  std::span<const double> sin_half) {
  prepare(circuit, cos_half, sin_half);
  std::transform(tables_.begin(), tables_.end(), single_tables_.begin(),
                 [](double v) { return static_cast<float>(v); });
  std::transform(matrices_.begin(), matrices_.end(), single_matrices_.begin(),
                 [](double v) { return static_cast<float>(v); });
}

// ---- per run ------------------------------------------------------------------------------

void EulerProgram::run_real_single(std::size_t pass, const SingleLayout& l, float* a,
                                   std::uint64_t t0, std::uint64_t t1) const noexcept {
  const int k = static_cast<int>(passes_[pass].bits.size());
  const float* m = single_matrices_.data() + matrix_at_[pass];
  const std::uint64_t* off = l.off.data();
  const unsigned* z = l.zeros.data();
#ifdef PQRL_FUSED_AVX2
  if (l.mode != 0) {
    const float* cs = m + (std::size_t{1} << (2 * k));
    switch (k) {
      case 1:
        product_single<1>(l.mode, a, off, l.p1, l.p2, cs, z, t0, t1);
        break;
      case 2:
        product_single<2>(l.mode, a, off, l.p1, l.p2, cs, z, t0, t1);
        break;
      case 3:
        product_single<3>(l.mode, a, off, l.p1, l.p2, cs, z, t0, t1);
        break;
      default:
        product_single<4>(l.mode, a, off, l.p1, l.p2, cs, z, t0, t1);
        break;
    }
    return;
  }
#endif
  switch (k) {
    case 1:
      real_portable_single<1>(a, off, m, z, t0, t1);
      break;
    case 2:
      real_portable_single<2>(a, off, m, z, t0, t1);
      break;
    case 3:
      real_portable_single<3>(a, off, m, z, t0, t1);
      break;
    default:
      real_portable_single<4>(a, off, m, z, t0, t1);
      break;
  }
}

void EulerProgram::run_diagonal_single(std::size_t pass, float* a, std::uint64_t h0,
                                       std::uint64_t h1) const noexcept {
  const Pass& p = passes_[pass];
  const float* high = single_tables_.data() + tables_at_[pass].high;
  const float* lows = single_tables_.data() + tables_at_[pass].low;
  const bool write = p.kind == Pass::Kind::init;
#ifdef PQRL_FUSED_AVX2
  if (avx2_ && low_bits_ >= 2) {  // rows of at least 4 amplitudes
    write ? diagonal_avx2_single<true>(a, low_bits_, high, lows, p.cross_bits, h0, h1)
          : diagonal_avx2_single<false>(a, low_bits_, high, lows, p.cross_bits, h0, h1);
    return;
  }
#endif
  write ? diagonal_portable_single<true>(a, low_bits_, high, lows, p.cross_bits, h0, h1)
        : diagonal_portable_single<false>(a, low_bits_, high, lows, p.cross_bits, h0, h1);
}

// The group walk of apply(circuit, double*), pass for pass and slice for slice.
void EulerProgram::apply(const Circuit& circuit, float* a) const {
  const int n = num_qubits_;
  const std::uint64_t dim = std::uint64_t{1} << n;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const Group& g = groups_[gi];
    switch (g.kind) {
      case Group::Kind::single: {
        const std::size_t pi = g.passes.front();
        const Pass& p = passes_[pi];
        if (p.kind == Pass::Kind::op) {
          const Op& op = circuit.ops()[p.items.front()];
          cnot_single(a, dim, bit_of(n, op.qubit0), bit_of(n, op.qubit1));
        } else {
          const SingleLayout& l = single_layouts_[pi];
          threaded(l.tiles,
                   [&](std::uint64_t t0, std::uint64_t t1) { run_real_single(pi, l, a, t0, t1); });
        }
        break;
      }
      case Group::Kind::chunked: {
        const unsigned cb = chunk_bits_;
        const std::uint64_t rows = std::uint64_t{1} << (cb - low_bits_);
        threaded(dim >> cb, [&](std::uint64_t c0, std::uint64_t c1) {
          for (std::uint64_t c = c0; c < c1; ++c) {
            float* chunk = a + 2 * (c << cb);
            for (const std::size_t pi : g.passes) {
              if (passes_[pi].kind == Pass::Kind::real) {
                const SingleLayout& l = single_layouts_[pi];
                run_real_single(pi, l, chunk, 0, l.tiles >> (static_cast<unsigned>(n) - cb));
              } else {
                run_diagonal_single(pi, a, c * rows, (c + 1) * rows);
              }
            }
          }
        });
        break;
      }
      case Group::Kind::gathered: {
        const auto local = static_cast<unsigned>(g.bits.size());
        const unsigned c = g.contiguous_bits;
        const std::vector<unsigned> far(g.bits.begin() + c, g.bits.end());
        const std::uint64_t segments = std::uint64_t{1} << (local - c);
        const std::size_t seg = std::size_t{2} << c;  // floats per segment
        const std::uint64_t chunks = dim >> local;
        const std::uint64_t slices =
            execution_.threads > 1 && n >= execution_.thread_min_qubits
                ? std::min<std::uint64_t>(static_cast<std::uint64_t>(execution_.threads), chunks)
                : 1;
        const auto& layouts = single_gathered_[gi];
        const auto body = [&](std::size_t slice, int) {
          float* buf = single_buffers_.data() + slice * (std::size_t{2} << local);
          for (std::uint64_t o = chunks * slice / slices; o < chunks * (slice + 1) / slices; ++o) {
            const std::uint64_t base = insert_zeros(o, g.bits.data(), static_cast<int>(local));
            for (std::uint64_t u = 0; u < segments; ++u)
              std::copy_n(a + 2 * (base + spread(u, far)), seg, buf + u * seg);
            for (std::size_t j = 0; j < g.passes.size(); ++j)
              run_real_single(g.passes[j], layouts[j], buf, 0, layouts[j].tiles);
            for (std::uint64_t u = 0; u < segments; ++u)
              std::copy_n(buf + u * seg, seg, a + 2 * (base + spread(u, far)));
          }
        };
        if (slices > 1) {
          parallel_for(static_cast<std::size_t>(slices), execution_.threads, body);
        } else {
          body(0, 0);
        }
        break;
      }
    }
  }
}

}  // namespace pqrl::quantum
