// The adjoint pass of EulerProgram (declared in euler_fusion.hpp).
//
// Walking the passes backwards with φ = the state after a pass and λ = (later passes)† M ψ,
// a gate exp(−iθP/2) has ∂<M>/∂θ = Im<λ|P|φ> with φ, λ taken right after it (Jones &
// Gacon; see adjoint.hpp). The passes hold no gate of the circuit one by one, so each
// derivative is read off the structure of the pass holding it:
// - A diagonal op (rzz, or the rz of an all-diagonal run) in a diagonal pass commutes with
//   the whole pass, so φ, λ after the pass will do: ∂ = Σ_i z(i)·w(i), w(i) = Im(conj(λ_i)φ_i),
//   z(i) = ±1 the generator's eigenvalue. w is summed in the sweep that un-applies the pass,
//   per (σ, l) and per row h, so each op's derivative is a short signed sum of a table.
// - A run U = G_m…G_1 on qubit q, written U = A·Ry(β)·B, sits at its real pass: the passes
//   between B, Ry(β) and A do not touch q, so they commute with it. For every one-qubit
//   Hermitian P, Im<λ|P|φ> = tr(P K) with the 2×2 Hermitian K = (k_x X + k_y Y + k_z Z)/2,
//   k_a = Im<λ|σ_a|φ> (σ_a on q), summed over the amplitude pairs of q in the sweep that
//   un-rotates the block (before un-rotating q). That K belongs to the point after Ry(β);
//   after A it is A K A†, and going back over a gate G, K ← G† K G (since
//   Im<G†λ|P|G†φ> = tr(G P G† K)). So d_t = tr(P_t K_t) for every gate of the run, from
//   three sums per qubit and 2×2 work.
// - A leading run (before any two-qubit gate on q) is a factor v_q of the product state
//   P = ⊗ v_q the init pass writes, φ = D·P (D: the pass's diagonal items). With λ' = conj(D)λ,
//   Σ φ_r conj(λ_c) over the other qubits = v_q(r)·conj(m_q(c)), m_q(c) the contraction of
//   λ' with conj(v) on every other qubit; one sweep gives the row sums g(h) and column
//   sums f(l) of λ'·conj(P), and m_q is a leave-one-out contraction of g (q high) or f (q low).
//   K = (R − R†)/2i of that R, walked back as above.
// Every sum runs over fixed slices of the chunks (sliced()), each in a fixed order, and the
// slices are added in slice order: the bits do not depend on the thread count.
#include <algorithm>
#include <cmath>

#include "pqrl/core/parallel.hpp"
#include "pqrl/quantum/euler_fusion.hpp"
#include "pqrl/quantum/fused_kernels.hpp"
#include "pqrl/quantum/kernels.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

namespace {

using detail::cd;
using detail::cmul;
using detail::gather;
using detail::insert_zeros;
using detail::parity_sign;
using detail::spread;
using detail::trainable;
#ifdef PQRL_FUSED_AVX2
using detail::load2;
using detail::store2;
#endif

constexpr std::size_t back_slices = 8;  // the constructor sizes the workspace for 8

// ---- real blocks: k sums at the rotation, then Ry(−β), on φ and λ ---------------------
// sums[3j..3j+2] += (k_z, k_x, k_y) of local bit j over the tiles [t0, t1):
// k_z = Σ Im(conj(y0)x0) − Im(conj(y1)x1), k_x = Σ Im(conj(y0)x1) + Im(conj(y1)x0),
// k_y = Σ Re(conj(y1)x0) − Re(conj(y0)x1) (x = φ, y = λ, 0/1 the value of the bit).

template <int K>
void real_backward_portable(double* phi, double* lam, const std::uint64_t* off, const double* cs,
                            const unsigned* zeros, std::uint64_t t0, std::uint64_t t1,
                            double* sums) noexcept {
  constexpr int d = 1 << K;
  double kz[K] = {}, kx[K] = {}, ky[K] = {};
  for (std::uint64_t t = t0; t < t1; ++t) {
    const std::uint64_t base = insert_zeros(t, zeros, K);
    double xr[d], xi[d], yr[d], yi[d];
    for (int r = 0; r < d; ++r) {
      const std::uint64_t o = 2 * (base + off[r]);
      xr[r] = phi[o];
      xi[r] = phi[o + 1];
      yr[r] = lam[o];
      yi[r] = lam[o + 1];
    }
    for (int j = 0; j < K; ++j) {
      const double c = cs[2 * j], s = cs[2 * j + 1];
      for (int r = 0; r < d; ++r) {
        if (r & (1 << j)) continue;
        const int u = r | (1 << j);
        kz[j] += (yr[r] * xi[r] - yi[r] * xr[r]) - (yr[u] * xi[u] - yi[u] * xr[u]);
        kx[j] += (yr[r] * xi[u] - yi[r] * xr[u]) + (yr[u] * xi[r] - yi[u] * xr[r]);
        ky[j] += (yr[u] * xr[r] + yi[u] * xi[r]) - (yr[r] * xr[u] + yi[r] * xi[u]);
        const double a0 = xr[r], a1 = xr[u], b0 = xi[r], b1 = xi[u];
        xr[r] = c * a0 + s * a1;
        xr[u] = c * a1 - s * a0;
        xi[r] = c * b0 + s * b1;
        xi[u] = c * b1 - s * b0;
        const double e0 = yr[r], e1 = yr[u], f0 = yi[r], f1 = yi[u];
        yr[r] = c * e0 + s * e1;
        yr[u] = c * e1 - s * e0;
        yi[r] = c * f0 + s * f1;
        yi[u] = c * f1 - s * f0;
      }
    }
    for (int r = 0; r < d; ++r) {
      const std::uint64_t o = 2 * (base + off[r]);
      phi[o] = xr[r];
      phi[o + 1] = xi[r];
      lam[o] = yr[r];
      lam[o + 1] = yi[r];
    }
  }
  for (int j = 0; j < K; ++j) {
    sums[3 * j] += kz[j];
    sums[3 * j + 1] += kx[j];
    sums[3 * j + 2] += ky[j];
  }
}

#ifdef PQRL_FUSED_AVX2
// Tiles [t0, t1) come in runs of consecutive tile indices whose bases step by a constant
// (the index bits below the first zero insert_zeros puts above them), so the kernels call
// insert_zeros once per run, not once per tile: `mask` selects the bits of t inside a run,
// 2^`shift` is the step of the base.
struct TileRuns {
  std::uint64_t mask;
  unsigned shift;
};
inline TileRuns tile_runs(const unsigned* zeros, int count) noexcept {
  int m = 0;
  while (m < count && zeros[m] == static_cast<unsigned>(m)) ++m;
  const unsigned bits = m < count ? zeros[m] - static_cast<unsigned>(m) : 62u;
  return {(std::uint64_t{1} << std::min(bits, 62u)) - 1, static_cast<unsigned>(m)};
}

// Two tiles per register as in the forward kernel. Ry(−β) on another bit of the block acts
// on φ and λ alike and commutes with σ_a on bit j, so every bit's sums may be taken from the
// tile as loaded, before any rotation. For K = 2 the z sums of both bits come from two
// accumulators (k_z0 = B1 − B2, k_z1 = B1 + B2 with B1 = A0 − A3, B2 = A1 − A2, A_r the
// Im(conj(y_r)x_r) lanes), four FMAs where per-bit sums take eight, and each x_r is
// permuted once; the x, y sums take four FMAs per pair; Ry(−β) eight operations per pair
// on φ and λ. Larger K: six FMAs per bit and pair, between the rotations.
template <int K, bool Contiguous>
__attribute__((target("avx2,fma"), always_inline)) inline void real_backward_body(
    double* phi, double* lam, const std::uint64_t* off, std::uint64_t pair, const double* cs,
    const unsigned* zeros, std::uint64_t t0, std::uint64_t t1, double* sums) noexcept {
  constexpr int d = 1 << K;
  __m256d c[K], s[K], az[K], ax[K], ay[K];
  for (int j = 0; j < K; ++j) {
    c[j] = _mm256_broadcast_sd(cs + 2 * j);
    s[j] = _mm256_broadcast_sd(cs + 2 * j + 1);
    az[j] = ax[j] = ay[j] = _mm256_setzero_pd();
  }
  const TileRuns runs = tile_runs(zeros, K + 1);
  for (std::uint64_t t = t0; t < t1;) {
    std::uint64_t base = insert_zeros(t, zeros, K + 1);
    const std::uint64_t end = std::min(t1, (t | runs.mask) + 1);
    for (; t < end; ++t, base += std::uint64_t{1} << runs.shift) {
      __m256d x[d], y[d];
      for (int r = 0; r < d; ++r) {
        x[r] = load2<Contiguous>(phi + 2 * (base + off[r]), pair);
        y[r] = load2<Contiguous>(lam + 2 * (base + off[r]), pair);
      }
      if constexpr (K == 2) {
        __m256d sx[d];
        for (int r = 0; r < d; ++r) sx[r] = _mm256_permute_pd(x[r], 0x5);
        az[0] = _mm256_fnmadd_pd(y[3], sx[3], _mm256_fmadd_pd(y[0], sx[0], az[0]));
        az[1] = _mm256_fnmadd_pd(y[2], sx[2], _mm256_fmadd_pd(y[1], sx[1], az[1]));
        constexpr int pairs[2][2][2] = {{{0, 1}, {2, 3}}, {{0, 2}, {1, 3}}};
        for (int j = 0; j < 2; ++j) {
          for (const auto& ru : pairs[j]) {
            const int r = ru[0], u = ru[1];
            ax[j] = _mm256_fmadd_pd(y[u], sx[r], _mm256_fmadd_pd(y[r], sx[u], ax[j]));
            ay[j] = _mm256_fnmadd_pd(y[r], x[u], _mm256_fmadd_pd(y[u], x[r], ay[j]));
          }
        }
      }
      for (int j = 0; j < K; ++j) {
        for (int r = 0; r < d; ++r) {
          if (r & (1 << j)) continue;
          const int u = r | (1 << j);
          const __m256d x0 = x[r], x1 = x[u], y0 = y[r], y1 = y[u];
          if constexpr (K != 2) {
            const __m256d sx0 = _mm256_permute_pd(x0, 0x5), sx1 = _mm256_permute_pd(x1, 0x5);
            az[j] = _mm256_fnmadd_pd(y1, sx1, _mm256_fmadd_pd(y0, sx0, az[j]));
            ax[j] = _mm256_fmadd_pd(y1, sx0, _mm256_fmadd_pd(y0, sx1, ax[j]));
            ay[j] = _mm256_fnmadd_pd(y0, x1, _mm256_fmadd_pd(y1, x0, ay[j]));
          }
          x[r] = _mm256_fmadd_pd(s[j], x1, _mm256_mul_pd(c[j], x0));
          x[u] = _mm256_fnmadd_pd(s[j], x0, _mm256_mul_pd(c[j], x1));
          y[r] = _mm256_fmadd_pd(s[j], y1, _mm256_mul_pd(c[j], y0));
          y[u] = _mm256_fnmadd_pd(s[j], y0, _mm256_mul_pd(c[j], y1));
        }
      }
      for (int r = 0; r < d; ++r) {
        store2<Contiguous>(phi + 2 * (base + off[r]), pair, x[r]);
        store2<Contiguous>(lam + 2 * (base + off[r]), pair, y[r]);
      }
    }
  }
  if constexpr (K == 2) {
    const __m256d b1 = az[0], b2 = az[1];
    az[0] = _mm256_sub_pd(b1, b2);
    az[1] = _mm256_add_pd(b1, b2);
  }
  for (int j = 0; j < K; ++j) {
    alignas(32) double z[4], xv[4], yv[4];
    _mm256_store_pd(z, az[j]);
    _mm256_store_pd(xv, ax[j]);
    _mm256_store_pd(yv, ay[j]);
    sums[3 * j] += (z[0] - z[1]) + (z[2] - z[3]);
    sums[3 * j + 1] += (xv[0] - xv[1]) + (xv[2] - xv[3]);
    sums[3 * j + 2] += (yv[0] + yv[1]) + (yv[2] + yv[3]);
  }
}

// sums[3j..3j+2] += (k_z, k_x, k_y) of local bit j over tiles [t0, t1), then Ry(−β) on
// φ and λ (see real_backward_body).
template <int K, bool Contiguous>
__attribute__((target("avx2,fma"))) void real_backward_avx2(
    double* phi, double* lam, const std::uint64_t* off, std::uint64_t pair, const double* cs,
    const unsigned* zeros, std::uint64_t t0, std::uint64_t t1, double* sums) noexcept {
  real_backward_body<K, Contiguous>(phi, lam, off, pair, cs, zeros, t0, t1, sums);
}

// Rows [h0, h1) of the init pass backwards (see back_init), two amplitudes per register.
__attribute__((target("avx2,fma"))) void init_backward_avx2(
    const double* phi, const double* lam, unsigned low_bits, const double* e_high,
    const double* q_low, const std::vector<unsigned>& cross, double* wl, double* wh, double* f,
    double* g, std::uint64_t h0, std::uint64_t h1) noexcept {
  const std::uint64_t width = std::uint64_t{1} << low_bits;
  for (std::uint64_t h = h0; h < h1; ++h) {
    const __m256d e = _mm256_broadcast_pd(reinterpret_cast<const __m128d*>(e_high + 2 * h));
    const std::uint64_t sigma = gather(h << low_bits, cross);
    const double* q = q_low + 2 * width * sigma;
    double* w = wl + sigma * width;
    double* fr = f + 2 * width * sigma;
    const double* p = phi + 2 * (h << low_bits);
    const double* l = lam + 2 * (h << low_bits);
    __m128d sum = _mm_setzero_pd();
    __m256d acc = _mm256_setzero_pd();
    for (std::uint64_t j = 0; j < width; j += 2) {
      const __m256d x = _mm256_loadu_pd(p + 2 * j), y = _mm256_loadu_pd(l + 2 * j);
      const __m256d v = _mm256_mul_pd(y, _mm256_permute_pd(x, 0x5));  // (y.re·x.im, y.im·x.re)
      const __m256d hs = _mm256_hsub_pd(v, v);
      const __m128d pr = _mm256_castpd256_pd128(_mm256_permute4x64_pd(hs, 0x8));
      _mm_storeu_pd(w + j, _mm_add_pd(_mm_loadu_pd(w + j), pr));
      sum = _mm_add_pd(sum, pr);
      acc = _mm256_add_pd(acc, detail::cmul_avx2(_mm256_loadu_pd(q + 2 * j), y));
      _mm256_storeu_pd(fr + 2 * j,
                       _mm256_add_pd(_mm256_loadu_pd(fr + 2 * j), detail::cmul_avx2(e, y)));
    }
    wh[h] = _mm_cvtsd_f64(sum) + _mm_cvtsd_f64(_mm_unpackhi_pd(sum, sum));
    const __m128d lo = _mm256_castpd256_pd128(acc), hi = _mm256_extractf128_pd(acc, 1);
    _mm_storeu_pd(g + 2 * h, _mm_add_pd(lo, hi));
  }
}
#endif

// The same, one amplitude at a time: w = Im(conj(λ)φ) into wl[σ][l] and wh[h];
// G(h) = Σ_l q[σ][l]·λ(h, l); F[σ][l] += e[h]·λ(h, l).
void init_backward_portable(const double* phi, const double* lam, unsigned low_bits,
                            const double* e_high, const double* q_low,
                            const std::vector<unsigned>& cross, double* wl, double* wh, double* f,
                            double* g, std::uint64_t h0, std::uint64_t h1) noexcept {
  const std::uint64_t width = std::uint64_t{1} << low_bits;
  for (std::uint64_t h = h0; h < h1; ++h) {
    const cd e(e_high[2 * h], e_high[2 * h + 1]);
    const std::uint64_t sigma = gather(h << low_bits, cross);
    const double* q = q_low + 2 * width * sigma;
    double* w = wl + sigma * width;
    double* fr = f + 2 * width * sigma;
    const double* p = phi + 2 * (h << low_bits);
    const double* l = lam + 2 * (h << low_bits);
    double sum = 0.0;
    cd acc(0.0, 0.0);
    for (std::uint64_t j = 0; j < width; ++j) {
      const cd x(p[2 * j], p[2 * j + 1]), y(l[2 * j], l[2 * j + 1]);
      const double v = y.real() * x.imag() - y.imag() * x.real();
      w[j] += v;
      sum += v;
      acc += cmul(cd(q[2 * j], q[2 * j + 1]), y);
      const cd fe = cmul(e, y);
      fr[2 * j] += fe.real();
      fr[2 * j + 1] += fe.imag();
    }
    wh[h] = sum;
    g[2 * h] = acc.real();
    g[2 * h + 1] = acc.imag();
  }
}

// The 2×2 matrix of a one-qubit gate, column-major (the simulator's kernels on |0>, |1>).
void gate_matrix(Gate gate, double c, double s, cd m[4]) noexcept {
  alignas(16) double u[8] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
  kernels::apply_gate(u, 2, gate, 0, 0, c, s);
  kernels::apply_gate(u + 4, 2, gate, 0, 0, c, s);
  for (int i = 0; i < 4; ++i) m[i] = cd(u[2 * i], u[2 * i + 1]);
}

}  // namespace

std::size_t EulerProgram::sliced(std::uint64_t count, const SliceBody& body) const {
  const auto slices = static_cast<std::size_t>(std::min<std::uint64_t>(back_slices, count));
  const auto c = static_cast<std::uint64_t>(slices);
  const auto run = [&](std::size_t i, int worker) {
    body(i, worker, count * i / c, count * (i + 1) / c);
  };
  if (execution_.threads > 1 && num_qubits_ >= execution_.thread_min_qubits && slices > 1) {
    parallel_for(slices, execution_.threads, run);
  } else {
    for (std::size_t i = 0; i < slices; ++i) run(i, 0);
  }
  return slices;
}

void EulerProgram::back_real(std::size_t pass, const Layout& l, double* phi, double* lam,
                             std::uint64_t t0, std::uint64_t t1, double* sums) const noexcept {
  const Pass& p = passes_[pass];
  const int k = static_cast<int>(p.bits.size());
  const double* cs = matrices_.data() + matrix_at_[pass] + (std::size_t{1} << (2 * k));
  const std::uint64_t* off = l.off.data();
  const unsigned* z = l.zeros.data();
  double local[3 * max_fusion_qubits] = {};
#ifdef PQRL_FUSED_AVX2
  if (l.avx2) {
    const std::uint64_t pair = l.pair;
#define PQRL_BACK_CASE(K)                                                               \
  l.contiguous ? real_backward_avx2<K, true>(phi, lam, off, pair, cs, z, t0, t1, local) \
               : real_backward_avx2<K, false>(phi, lam, off, pair, cs, z, t0, t1, local)
    switch (k) {
      case 1:
        PQRL_BACK_CASE(1);
        break;
      case 2:
        PQRL_BACK_CASE(2);
        break;
      case 3:
        PQRL_BACK_CASE(3);
        break;
      default:
        PQRL_BACK_CASE(4);
        break;
    }
#undef PQRL_BACK_CASE
  } else
#endif
  {
    switch (k) {
      case 1:
        real_backward_portable<1>(phi, lam, off, cs, z, t0, t1, local);
        break;
      case 2:
        real_backward_portable<2>(phi, lam, off, cs, z, t0, t1, local);
        break;
      case 3:
        real_backward_portable<3>(phi, lam, off, cs, z, t0, t1, local);
        break;
      default:
        real_backward_portable<4>(phi, lam, off, cs, z, t0, t1, local);
        break;
    }
  }
  // Local bit j of the block is the rotation item on bits[j].
  for (const std::uint32_t it : p.items) {
    const auto j = static_cast<std::size_t>(
        std::find(p.bits.begin(), p.bits.end(), items_[it].bit0) - p.bits.begin());
    double* out = sums + 3 * static_cast<std::size_t>(items_[it].index);
    for (std::size_t a = 0; a < 3; ++a) out[a] += local[3 * j + a];
  }
}

void EulerProgram::back_diagonal(std::size_t pass, double* phi, double* lam, std::uint64_t h0,
                                 std::uint64_t h1, double* w_low) const noexcept {
  const Pass& p = passes_[pass];
  const double* high = tables_.data() + tables_at_[pass].high;
  const double* lows = tables_.data() + tables_at_[pass].low;
  const unsigned low = low_bits_;
  if (needs_w_[pass]) {
#ifdef PQRL_FUSED_AVX2
    if (avx2_) {
      detail::diagonal_backward_avx2(phi, lam, low, high, lows, p.cross_bits, w_low, w_high_.data(),
                                     h0, h1);
      return;
    }
#endif
    detail::diagonal_backward_portable(phi, lam, low, high, lows, p.cross_bits, w_low,
                                       w_high_.data(), h0, h1);
    return;
  }
  for (double* a : {phi, lam}) {
#ifdef PQRL_FUSED_AVX2
    if (avx2_) {
      detail::diagonal_avx2<detail::DiagonalMode::conjugate>(a, low, high, lows, p.cross_bits, h0,
                                                             h1);
      continue;
    }
#endif
    detail::diagonal_portable<detail::DiagonalMode::conjugate>(a, low, high, lows, p.cross_bits, h0,
                                                               h1);
  }
}

void EulerProgram::back_init(double* phi, double* lam, std::uint64_t h0, std::uint64_t h1,
                             double* w_low, double* f) const noexcept {
  const Pass& p = passes_.front();
#ifdef PQRL_FUSED_AVX2
  if (avx2_) {
    init_backward_avx2(phi, lam, low_bits_, e_high_.data(), q_low_.data(), p.cross_bits, w_low,
                       w_high_.data(), f, g_rows_.data(), h0, h1);
    return;
  }
#endif
  init_backward_portable(phi, lam, low_bits_, e_high_.data(), q_low_.data(), p.cross_bits, w_low,
                         w_high_.data(), f, g_rows_.data(), h0, h1);
}

// The init pass's diagonal D (its items without the initial vectors) as two tables, and
// the conjugates of D·P split into e[h] = conj(D_high[h]·P_high[h]) and
// q[σ][l] = conj(D_low[σ][l]·P_low[l]): the init sweep then needs one complex product per
// amplitude for each sum, G(h) = Σ_l q[σ][l]·λ(h, l) and F[σ][l] = Σ_h e[h]·λ(h, l).
void EulerProgram::prepare_back(const Circuit& circuit) const {
  const unsigned low = low_bits_;
  const auto n = static_cast<unsigned>(num_qubits_);
  const std::uint64_t highs = std::uint64_t{1} << (n - low);
  const std::uint64_t width = std::uint64_t{1} << low;
  const Pass& init = passes_.front();
  double* dh = d_tables_.data();
  double* dl = d_tables_.data() + 2 * highs;
  fill_tables(circuit, init, true, cos_, sin_, dh, dl, back_scratch_.data());
  // P(i) = Π_q v_q(bit of i); v_q = factors_[2q], factors_[2q + 1] (|0> without a leading run).
  const auto product = [&](std::uint64_t i, bool high_part) {
    cd t(1.0, 0.0);
    for (unsigned q = 0; q < n; ++q) {
      const unsigned b = bit_of(static_cast<int>(n), static_cast<int>(q));
      if ((b >= low) != high_part) continue;
      t = cmul(t, factors_[2 * q + ((i >> b) & 1)]);
    }
    return t;
  };
  for (std::uint64_t h = 0; h < highs; ++h) {
    const cd e = std::conj(cmul(cd(dh[2 * h], dh[2 * h + 1]), product(h << low, true)));
    e_high_[2 * h] = e.real();
    e_high_[2 * h + 1] = e.imag();
  }
  const std::uint64_t patterns = std::uint64_t{1} << init.cross_bits.size();
  for (std::uint64_t l = 0; l < width; ++l) back_scratch_[l] = product(l, false);
  for (std::uint64_t sigma = 0; sigma < patterns; ++sigma) {
    for (std::uint64_t l = 0; l < width; ++l) {
      const std::size_t o = 2 * (sigma * width + l);
      const cd q = std::conj(cmul(cd(dl[o], dl[o + 1]), back_scratch_[l]));
      q_low_[o] = q.real();
      q_low_[o + 1] = q.imag();
    }
  }
}

// d_t = tr(P_t K_t) for the gates of `run` from the last back, K_{t−1} = G_t† K_t G_t;
// k is K after the run's last gate, row-major.
void EulerProgram::walk_run(const Circuit& circuit, const Run& run, cd k[4],
                            std::span<double> per_op) const {
  const auto& ops = circuit.ops();
  for (std::size_t t = run.ops.size(); t-- > 0;) {
    const std::uint32_t g = run.ops[t];
    const Op& op = ops[g];
    if (trainable(op)) {
      double d = 0.0;
      switch (op.gate) {
        case Gate::rx:  // tr(X K) = K01 + K10
          d = k[1].real() + k[2].real();
          break;
        case Gate::ry:  // tr(Y K) = i(K01 − K10)
          d = k[2].imag() - k[1].imag();
          break;
        default:  // rz: tr(Z K) = K00 − K11
          d = k[0].real() - k[3].real();
          break;
      }
      per_op[g] = d;
    }
    if (t == 0) break;
    cd m[4];  // column-major: m[0] = G00, m[1] = G10, m[2] = G01, m[3] = G11
    gate_matrix(op.gate, cos_[g], sin_[g], m);
    const cd g00 = m[0], g10 = m[1], g01 = m[2], g11 = m[3];
    // T = K G, then K' = G† T.
    const cd t00 = k[0] * g00 + k[1] * g10, t01 = k[0] * g01 + k[1] * g11;
    const cd t10 = k[2] * g00 + k[3] * g10, t11 = k[2] * g01 + k[3] * g11;
    k[0] = std::conj(g00) * t00 + std::conj(g10) * t10;
    k[1] = std::conj(g00) * t01 + std::conj(g10) * t11;
    k[2] = std::conj(g01) * t00 + std::conj(g11) * t10;
    k[3] = std::conj(g01) * t01 + std::conj(g11) * t11;
  }
}

void EulerProgram::derivatives(const Circuit& circuit, std::size_t pi, std::size_t slices,
                               std::span<double> per_op) const {
  const Pass& p = passes_[pi];
  const auto& ops = circuit.ops();
  const auto n = static_cast<unsigned>(num_qubits_);
  const unsigned low = low_bits_;
  const std::uint64_t highs = std::uint64_t{1} << (n - low);
  const std::uint64_t width = std::uint64_t{1} << low;
  if (p.kind == Pass::Kind::real) {
    for (const std::uint32_t it : p.items) {
      const std::uint32_t slot = items_[it].index;
      const int r = rotation_run_[slot];
      if (r < 0) continue;
      double kv[3] = {0.0, 0.0, 0.0};
      for (std::size_t s = 0; s < slices; ++s)
        for (std::size_t a = 0; a < 3; ++a)
          kv[a] += k_sums_[(s * rotation_run_.size() + slot) * 3 + a];
      // K = (k_x X + k_y Y + k_z Z)/2 after Ry(β); after A = diag(a0, a1): A K A†.
      const Run& run = runs_[static_cast<std::size_t>(r)];
      const cd a0 = factors_[2 * run.after], a1 = factors_[2 * run.after + 1];
      const cd k01(0.5 * kv[1], -0.5 * kv[2]);
      cd k[4] = {cd(0.5 * kv[0], 0.0), a0 * k01 * std::conj(a1),
                 a1 * std::conj(k01) * std::conj(a0), cd(-0.5 * kv[0], 0.0)};
      walk_run(circuit, run, k, per_op);
    }
    return;
  }
  if (p.kind == Pass::Kind::op) return;
  const std::uint64_t patterns = std::uint64_t{1} << p.cross_bits.size();
  const std::size_t size = static_cast<std::size_t>(patterns * width);
  const bool w_used = needs_w_[pi] || p.kind == Pass::Kind::init;
  if (w_used) {
    for (std::size_t s = 1; s < slices; ++s)
      for (std::size_t i = 0; i < size; ++i) w_low_[i] += w_low_[s * w_stride_ + i];
  }
  // Σ_i z(i)·w(i) for the generator Z_b0 (b1 < 0) or Z_b0 Z_b1, from the table that holds
  // its bits: the row sums when both are high bits, else the (σ, l) sums.
  const auto from_w = [&](unsigned b0, int b1) {
    double d = 0.0;
    if (b0 >= low && (b1 < 0 || static_cast<unsigned>(b1) >= low)) {
      for (std::uint64_t h = 0; h < highs; ++h) d += parity_sign(b0, b1, h << low) * w_high_[h];
    } else {
      for (std::uint64_t sigma = 0; sigma < patterns; ++sigma) {
        const std::uint64_t hb = spread(sigma, p.cross_bits);
        for (std::uint64_t j = 0; j < width; ++j)
          d += parity_sign(b0, b1, hb | j) * w_low_[sigma * width + j];
      }
    }
    return d;
  };
  if (w_used) {
    for (const std::uint32_t it : p.items) {
      const Item& item = items_[it];
      if (item.kind == Item::Kind::op) {
        if (trainable(ops[item.index])) per_op[item.index] = from_w(item.bit0, item.bit1);
      } else if (item.kind == Item::Kind::factor && it >= n && factor_run_[item.index] >= 0) {
        // An all-diagonal run: every rz of it has the derivative of Z on its qubit.
        const Run& run = runs_[static_cast<std::size_t>(factor_run_[item.index])];
        double d = 0.0;
        bool done = false;
        for (const std::uint32_t g : run.ops) {
          if (!trainable(ops[g])) continue;
          if (!done) d = from_w(run.bit, -1);
          done = true;
          per_op[g] = d;
        }
      }
    }
  }
  if (p.kind != Pass::Kind::init) return;
  // Leading runs: g(h) = conj(D_high[h])·G(h), f(l) = Σ_σ conj(D_low[σ][l])·F[σ][l].
  const double* dh = d_tables_.data();
  const double* dl = d_tables_.data() + 2 * highs;
  for (std::size_t s = 1; s < slices; ++s)
    for (std::size_t i = 0; i < 2 * size; ++i) f_sums_[i] += f_sums_[s * f_stride_ + i];
  for (std::uint64_t h = 0; h < highs; ++h) {
    const cd g =
        cmul(std::conj(cd(dh[2 * h], dh[2 * h + 1])), cd(g_rows_[2 * h], g_rows_[2 * h + 1]));
    g_rows_[2 * h] = g.real();
    g_rows_[2 * h + 1] = g.imag();
  }
  for (std::uint64_t l = 0; l < width; ++l) {
    cd f(0.0, 0.0);
    for (std::uint64_t sigma = 0; sigma < patterns; ++sigma) {
      const std::size_t o = 2 * (sigma * width + l);
      f += cmul(std::conj(cd(dl[o], dl[o + 1])), cd(f_sums_[o], f_sums_[o + 1]));
    }
    back_scratch_[l] = f;
  }
  for (unsigned q = 0; q < n; ++q) {
    const int r = leading_run_[q];
    if (r < 0) continue;
    const Run& run = runs_[static_cast<std::size_t>(r)];
    if (std::none_of(run.ops.begin(), run.ops.end(),
                     [&](std::uint32_t g) { return trainable(ops[g]); }))
      continue;
    const unsigned b = run.bit;
    const bool high_q = b >= low;
    // m(c) = Σ over the half holding q of [bit q = c]·(row or column sum)·Π conj(v_q')
    // over the other qubits of that half.
    cd m[2] = {cd(0.0, 0.0), cd(0.0, 0.0)};
    const std::uint64_t count = high_q ? highs : width;
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t index = high_q ? i << low : i;
      cd t = high_q ? cd(g_rows_[2 * i], g_rows_[2 * i + 1]) : back_scratch_[i];
      for (unsigned q2 = 0; q2 < n; ++q2) {
        const unsigned b2 = bit_of(static_cast<int>(n), static_cast<int>(q2));
        if (q2 == q || (b2 >= low) != high_q) continue;
        t = cmul(t, std::conj(factors_[2 * q2 + ((index >> b2) & 1)]));
      }
      m[(index >> b) & 1] += t;
    }
    // R(r, c) = v(r)·conj(m(c)), K = (R − R†)/2i.
    const cd v[2] = {factors_[2 * q], factors_[2 * q + 1]};
    cd rr[4];
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) rr[2 * a + c] = v[a] * std::conj(m[c]);
    const cd two_i(0.0, 2.0);
    cd k[4];
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) k[2 * a + c] = (rr[2 * a + c] - std::conj(rr[2 * c + a])) / two_i;
    walk_run(circuit, run, k, per_op);
  }
}

void EulerProgram::backward(const Circuit& circuit, double* phi, double* lam,
                            std::span<double> per_op) const {
  const int n = num_qubits_;
  const auto un = static_cast<unsigned>(n);
  const std::uint64_t dim = std::uint64_t{1} << n;
  prepare_back(circuit);
  const std::size_t slots = rotation_run_.size();
  const auto sums = [&](std::size_t slice) { return k_sums_.data() + slice * 3 * slots; };
  for (std::size_t gi = groups_.size(); gi-- > 0;) {
    const Group& g = groups_[gi];
    std::fill(k_sums_.begin(), k_sums_.end(), 0.0);
    std::size_t slices = 1;
    switch (g.kind) {
      case Group::Kind::single: {
        const std::size_t pi = g.passes.front();
        const Pass& p = passes_[pi];
        if (p.kind == Pass::Kind::op) {
          // A cnot (the only op pass) is its own inverse.
          const Op& op = circuit.ops()[p.items.front()];
          for (double* a : {phi, lam})
            kernels::apply_gate(a, dim, op.gate, bit_of(n, op.qubit0), bit_of(n, op.qubit1), 1.0,
                                0.0);
        } else {
          slices = sliced(layouts_[pi].tiles,
                          [&](std::size_t s, int, std::uint64_t t0, std::uint64_t t1) {
                            back_real(pi, layouts_[pi], phi, lam, t0, t1, sums(s));
                          });
        }
        break;
      }
      case Group::Kind::chunked: {
        const unsigned cb = chunk_bits_;
        const std::uint64_t rows = std::uint64_t{1} << (cb - low_bits_);
        const bool init = passes_[g.passes.front()].kind == Pass::Kind::init;
        const bool diagonal = passes_[g.passes.front()].kind != Pass::Kind::real;
        if (diagonal) {
          std::fill(w_low_.begin(), w_low_.end(), 0.0);
          if (init) std::fill(f_sums_.begin(), f_sums_.end(), 0.0);
        }
        slices = sliced(dim >> cb, [&](std::size_t s, int, std::uint64_t c0, std::uint64_t c1) {
          for (std::uint64_t c = c0; c < c1; ++c) {
            double* pc = phi + 2 * (c << cb);
            double* lc = lam + 2 * (c << cb);
            for (std::size_t j = g.passes.size(); j-- > 0;) {
              const std::size_t pi = g.passes[j];
              const Pass::Kind kind = passes_[pi].kind;
              if (kind == Pass::Kind::real) {
                const Layout& l = layouts_[pi];
                back_real(pi, l, pc, lc, 0, l.tiles >> (un - cb), sums(s));
              } else if (kind == Pass::Kind::init) {
                back_init(phi, lam, c * rows, (c + 1) * rows, w_low_.data() + s * w_stride_,
                          f_sums_.data() + s * f_stride_);
              } else {
                back_diagonal(pi, phi, lam, c * rows, (c + 1) * rows,
                              w_low_.data() + s * w_stride_);
              }
            }
          }
        });
        break;
      }
      case Group::Kind::gathered: {
        // In place, chunk by chunk: the forward copies a chunk into a buffer and back, which
        // for two vectors costs more than the blocks themselves; here each pass runs on the
        // chunk's segments where they lie (2^c contiguous amplitudes each, every block bit
        // above them), and the chunk of φ and λ (2 · 2^chunk_bits amplitudes) stays in L2
        // from the group's first pass to its last.
        const auto local = static_cast<int>(g.bits.size());
        const unsigned c = g.contiguous_bits;
        slices = sliced(dim >> local, [&](std::size_t s, int, std::uint64_t o0, std::uint64_t o1) {
          for (std::uint64_t o = o0; o < o1; ++o) {
            const std::uint64_t base = insert_zeros(o, g.bits.data(), local);
            for (std::size_t j = g.passes.size(); j-- > 0;) {
              const std::size_t pi = g.passes[j];
              const Layout& l = layouts_[pi];
              const std::vector<unsigned>& block = passes_[pi].bits;
              // The chunk's far bits outside the block: one segment run per pattern.
              unsigned rest[64];
              std::size_t count = 0;
              for (std::size_t b = c; b < g.bits.size(); ++b)
                if (std::find(block.begin(), block.end(), g.bits[b]) == block.end())
                  rest[count++] = g.bits[b];
              // Every block bit is ≥ c, so tiles below 2^c (2^(c−1) register pairs with the
              // AVX2 pair bit 0) map to the segment's first 2^c amplitudes unchanged.
              const std::uint64_t tiles = std::uint64_t{1} << (l.avx2 ? c - 1 : c);
              for (std::uint64_t v = 0; v < (std::uint64_t{1} << count); ++v) {
                std::uint64_t at = base;
                for (std::size_t b = 0; b < count; ++b) at |= ((v >> b) & 1) << rest[b];
                back_real(pi, l, phi + 2 * at, lam + 2 * at, 0, tiles, sums(s));
              }
            }
          }
        });
        break;
      }
    }
    for (const std::size_t pi : g.passes) derivatives(circuit, pi, slices, per_op);
  }
}

}  // namespace pqrl::quantum
