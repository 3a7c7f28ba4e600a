#include "pqrl/quantum/euler_fusion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pqrl/core/parallel.hpp"
#include "pqrl/quantum/fused_kernels.hpp"
#include "pqrl/quantum/kernels.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

namespace {

using detail::add_bit;
using detail::cd;
using detail::cmul;
using detail::contains;
using detail::diagonal_factor;
using detail::gather;
using detail::insert_zeros;
using detail::spread;

// ---- real blocks: y = M x per tile of 2^K amplitudes, M real and row-major ----------

template <int K>
void real_portable(double* a, const std::uint64_t* off, const double* m, const unsigned* zeros,
                   std::uint64_t t0, std::uint64_t t1) noexcept {
  constexpr int d = 1 << K;
  for (std::uint64_t t = t0; t < t1; ++t) {
    const std::uint64_t base = insert_zeros(t, zeros, K);
    double xr[d], xi[d];
    for (int c = 0; c < d; ++c) {
      xr[c] = a[2 * (base + off[c])];
      xi[c] = a[2 * (base + off[c]) + 1];
    }
    for (int r = 0; r < d; ++r) {
      double yr = 0.0, yi = 0.0;
      for (int c = 0; c < d; ++c) {
        yr += m[r * d + c] * xr[c];
        yi += m[r * d + c] * xi[c];
      }
      a[2 * (base + off[r])] = yr;
      a[2 * (base + off[r]) + 1] = yi;
    }
  }
}

#ifdef PQRL_FUSED_AVX2
// Two tiles per register (the tile at base and the one at base + 2^f, f the lowest bit
// outside the block), one amplitude of each in a 256-bit lane pair.
// A real block is ⊗_j Ry(β_j), so each local bit j rotates
// the register pairs (x_r, x_{r+2^j}) by (c_j, s_j) in place: 2 multiplies and 2 FMAs per
// pair and bit, K per amplitude instead of 2^(K−1), with the tile in registers throughout.
template <int K, bool Contiguous>
__attribute__((target("avx2,fma"))) void product_avx2(double* a, const std::uint64_t* off,
                                                      std::uint64_t pair, const double* cs,
                                                      const unsigned* zeros, std::uint64_t t0,
                                                      std::uint64_t t1) noexcept {
  constexpr int d = 1 << K;
  __m256d c[K], s[K];
  for (int j = 0; j < K; ++j) {
    c[j] = _mm256_broadcast_sd(cs + 2 * j);
    s[j] = _mm256_broadcast_sd(cs + 2 * j + 1);
  }
  for (std::uint64_t t = t0; t < t1; ++t) {
    const std::uint64_t base = insert_zeros(t, zeros, K + 1);
    __m256d x[d];
    for (int r = 0; r < d; ++r) {
      const double* p = a + 2 * (base + off[r]);
      if constexpr (Contiguous) {
        x[r] = _mm256_loadu_pd(p);
      } else {
        x[r] = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_pd(p)),
                                    _mm_load_pd(p + 2 * pair), 1);
      }
    }
    for (int j = 0; j < K; ++j) {
      for (int r = 0; r < d; ++r) {
        if (r & (1 << j)) continue;
        const __m256d x0 = x[r], x1 = x[r | (1 << j)];
        x[r] = _mm256_fnmadd_pd(s[j], x1, _mm256_mul_pd(c[j], x0));
        x[r | (1 << j)] = _mm256_fmadd_pd(s[j], x0, _mm256_mul_pd(c[j], x1));
      }
    }
    for (int r = 0; r < d; ++r) {
      double* p = a + 2 * (base + off[r]);
      if constexpr (Contiguous) {
        _mm256_storeu_pd(p, x[r]);
      } else {
        _mm_store_pd(p, _mm256_castpd256_pd128(x[r]));
        _mm_store_pd(p + 2 * pair, _mm256_extractf128_pd(x[r], 1));
      }
    }
  }
}

#endif

}  // namespace

// ---- the plan -------------------------------------------------------------------------

EulerProgram::EulerProgram(const Circuit& circuit, int max_block_qubits, FusedExecution execution)
    : num_qubits_(circuit.num_qubits()),
      low_bits_(static_cast<unsigned>((circuit.num_qubits() + 1) / 2)),
      execution_(execution),
      avx2_(execution.simd && detail::has_avx2()) {
  if (max_block_qubits < 2 || max_block_qubits > max_fusion_qubits) {
    throw std::invalid_argument(fmt::format("fusion: blocks of {} qubits outside [2, {}]",
                                            max_block_qubits, max_fusion_qubits));
  }
  if (execution.threads < 1) {
    throw std::invalid_argument(
        fmt::format("fusion: threads {} must be at least 1", execution.threads));
  }
  if (execution.cache_qubits < 1 || execution.cache_qubits > 30) {
    throw std::invalid_argument(fmt::format(
        "fusion: cache chunks of 2^{} amplitudes outside [2^1, 2^30]", execution.cache_qubits));
  }
  const int n = num_qubits_;
  const auto nq = static_cast<std::size_t>(n);
  // Items 0…n−1: the initial vector of each qubit (slot q), |0> unless a leading run sets it.
  std::uint32_t factor_slots = static_cast<std::uint32_t>(n), rotation_slots = 0;
  for (int q = 0; q < n; ++q)
    items_.push_back({Item::Kind::factor, static_cast<std::uint32_t>(q), bit_of(n, q), -1});
  std::vector<int> open(nq, -1);
  std::vector<bool> entangled(nq, false);
  const auto close = [&](int q) {
    const auto qi = static_cast<std::size_t>(q);
    if (open[qi] < 0) return;
    Run& r = runs_[static_cast<std::size_t>(open[qi])];
    open[qi] = -1;
    if (r.leading) return;  // part of the initial vector
    r.before = factor_slots++;
    items_.push_back({Item::Kind::factor, r.before, r.bit, -1});
    if (r.diagonal) return;
    r.rotation = rotation_slots++;
    r.after = factor_slots++;
    items_.push_back({Item::Kind::rotation, r.rotation, r.bit, -1});
    items_.push_back({Item::Kind::factor, r.after, r.bit, -1});
  };
  const auto& ops = circuit.ops();
  for (std::size_t g = 0; g < ops.size(); ++g) {
    const Op& op = ops[g];
    if (!is_two_qubit(op.gate)) {
      const auto q = static_cast<std::size_t>(op.qubit0);
      if (open[q] < 0) {
        open[q] = static_cast<int>(runs_.size());
        const bool leading = !entangled[q];
        runs_.push_back({{},
                         bit_of(n, op.qubit0),
                         leading,
                         true,
                         leading ? static_cast<std::uint32_t>(q) : 0u,
                         0u,
                         0u});
      }
      Run& r = runs_[static_cast<std::size_t>(open[q])];
      r.ops.push_back(static_cast<std::uint32_t>(g));
      if (!is_diagonal(op.gate)) r.diagonal = false;
      continue;
    }
    close(op.qubit0);
    close(op.qubit1);
    entangled[static_cast<std::size_t>(op.qubit0)] = true;
    entangled[static_cast<std::size_t>(op.qubit1)] = true;
    items_.push_back({Item::Kind::op, static_cast<std::uint32_t>(g), bit_of(n, op.qubit0),
                      static_cast<int>(bit_of(n, op.qubit1))});
  }
  for (int q = 0; q < n; ++q) close(q);
  factors_.assign(2 * factor_slots, cd(1.0, 0.0));
  rotations_.assign(2 * rotation_slots, 0.0);

  // Group the items into passes: an item joins the earliest pass after every pass that
  // touches its bits (it commutes with the passes in between) that can take it.
  Pass init;
  init.kind = Pass::Kind::init;
  for (std::uint32_t q = 0; q < nq; ++q) {
    init.items.push_back(q);
    add_bit(init.bits, bit_of(n, static_cast<int>(q)));
  }
  passes_.push_back(std::move(init));
  std::vector<int> last(nq, 0);
  const auto k = static_cast<std::size_t>(max_block_qubits);
  for (std::size_t it = nq; it < items_.size(); ++it) {
    const Item& item = items_[it];
    std::vector<unsigned> q{item.bit0};
    if (item.bit1 >= 0) q.push_back(static_cast<unsigned>(item.bit1));
    int from = 0;
    for (const unsigned b : q) from = std::max(from, last[b]);
    const bool diagonal = item.kind == Item::Kind::factor ||
                          (item.kind == Item::Kind::op && is_diagonal(ops[item.index].gate));
    const auto cross_after = [&](const Pass& p) {
      std::vector<unsigned> cross = p.cross_bits;
      if (q.size() == 2 && ((q[0] < low_bits_) != (q[1] < low_bits_))) {
        add_bit(cross, std::max(q[0], q[1]));
      }
      return cross;
    };
    int chosen = -1;
    for (std::size_t j = static_cast<std::size_t>(from); j < passes_.size() && chosen < 0; ++j) {
      const Pass& p = passes_[j];
      if (diagonal && (p.kind == Pass::Kind::init || p.kind == Pass::Kind::diagonal) &&
          cross_after(p).size() <= static_cast<std::size_t>(max_cross_bits)) {
        chosen = static_cast<int>(j);
      }
      if (item.kind == Item::Kind::rotation && p.kind == Pass::Kind::real &&
          p.bits.size() + (contains(p.bits, q[0]) ? 0 : 1) <= k) {
        chosen = static_cast<int>(j);
      }
    }
    if (chosen < 0) {
      // A new pass goes right after the last one touching its bits, not at the end: the
      // passes after that one commute with it, and an early pass leaves room for the
      // items that must follow it (a run's a-factor after its rotation) to join the
      // diagonal passes already there.
      Pass p;
      p.kind = diagonal ? Pass::Kind::diagonal
                        : (item.kind == Item::Kind::rotation ? Pass::Kind::real : Pass::Kind::op);
      chosen = from + 1;
      passes_.insert(passes_.begin() + chosen, std::move(p));
      for (int& l : last)
        if (l >= chosen) ++l;
    }
    Pass& p = passes_[static_cast<std::size_t>(chosen)];
    if (diagonal) p.cross_bits = cross_after(p);
    for (const unsigned b : q) {
      add_bit(p.bits, b);
      last[b] = chosen;
    }
    p.items.push_back(p.kind == Pass::Kind::op ? item.index : static_cast<std::uint32_t>(it));
  }

  // Workspace.
  std::size_t tables = 0, matrices = 0;
  const std::size_t highs = std::size_t{1} << (static_cast<unsigned>(n) - low_bits_);
  const std::size_t width = std::size_t{1} << low_bits_;
  for (const Pass& p : passes_) {
    Tables t{0, 0};
    std::size_t m = 0;
    if (p.kind == Pass::Kind::init || p.kind == Pass::Kind::diagonal) {
      t.high = tables;
      tables += 2 * highs;
      t.low = tables;
      tables += 2 * (width << p.cross_bits.size());
    } else if (p.kind == Pass::Kind::real) {
      const std::size_t d = std::size_t{1} << p.bits.size();
      m = matrices;
      matrices += d * d + 2 * p.bits.size();  // M, then (c_j, s_j) per local bit
    }
    tables_at_.push_back(t);
    matrix_at_.push_back(m);
    layouts_.push_back(p.kind == Pass::Kind::real ? layout(p.bits, static_cast<unsigned>(n))
                                                  : Layout{});
  }
  tables_.assign(tables, 0.0);
  matrices_.assign(matrices, 0.0);
  scratch_.assign(width, cd(1.0, 0.0));
  cos_.assign(ops.size(), 1.0);
  sin_.assign(ops.size(), 0.0);
  plan_groups();

  // The backward plan and workspace (allocated here: no allocation per gradient).
  rotation_run_.assign(rotation_slots, -1);
  factor_run_.assign(factor_slots, -1);
  leading_run_.assign(nq, -1);
  for (std::size_t r = 0; r < runs_.size(); ++r) {
    const Run& run = runs_[r];
    if (run.leading) {
      leading_run_[run.before] = static_cast<int>(r);
    } else if (run.diagonal) {
      factor_run_[run.before] = static_cast<int>(r);
    } else {
      rotation_run_[run.rotation] = static_cast<int>(r);
    }
  }
  const auto run_trains = [&](int r) {
    if (r < 0) return false;
    const auto& g = runs_[static_cast<std::size_t>(r)].ops;
    return std::any_of(g.begin(), g.end(),
                       [&](std::uint32_t k) { return detail::trainable(ops[k]); });
  };
  std::size_t w_size = 0;
  for (const Pass& p : passes_) {
    bool needs = false;
    if (p.kind == Pass::Kind::init || p.kind == Pass::Kind::diagonal) {
      for (const std::uint32_t it : p.items) {
        const Item& item = items_[it];
        if (item.kind == Item::Kind::op) needs = needs || detail::trainable(ops[item.index]);
        if (item.kind == Item::Kind::factor && it >= nq)
          needs = needs || run_trains(factor_run_[item.index]);
      }
      w_size = std::max(w_size, width << p.cross_bits.size());
    }
    needs_w_.push_back(needs);
  }
  const std::size_t slices = 8;  // see sliced()
  w_stride_ = w_size;
  w_low_.assign(slices * w_size, 0.0);
  w_high_.assign(highs, 0.0);
  k_sums_.assign(slices * 3 * rotation_slots, 0.0);
  const std::size_t init_low = width << passes_.front().cross_bits.size();
  f_stride_ = 2 * init_low;
  f_sums_.assign(slices * f_stride_, 0.0);
  g_rows_.assign(2 * highs, 0.0);
  d_tables_.assign(2 * highs + 2 * init_low, 0.0);
  e_high_.assign(2 * highs, 0.0);
  q_low_.assign(2 * init_low, 0.0);
  back_scratch_.assign(width, cd(1.0, 0.0));
  plan_single();
}

EulerProgram::Layout EulerProgram::layout(const std::vector<unsigned>& bits,
                                          unsigned dim_bits) const {
  Layout l;
  const std::size_t d = std::size_t{1} << bits.size();
  for (std::size_t r = 0; r < d; ++r) {
    std::uint64_t o = 0;
    for (std::size_t j = 0; j < bits.size(); ++j)
      o |= static_cast<std::uint64_t>((r >> j) & 1) << bits[j];
    l.off.push_back(o);
  }
  l.zeros = bits;
  l.avx2 = avx2_ && bits.size() < dim_bits;
  if (l.avx2) {
    unsigned f = 0;
    while (contains(bits, f)) ++f;
    add_bit(l.zeros, f);
    l.pair = std::uint64_t{1} << f;
    l.contiguous = f == 0;
  }
  l.tiles = (std::uint64_t{1} << dim_bits) >> l.zeros.size();
  return l;
}

// Groups for cache blocking. Between two diagonal (or op) passes the real passes act on
// disjoint bits (a qubit's next rotation follows its run's a-factor, a two-qubit gate and
// the next b-factor, all diagonal), so they commute and may be split freely: the ones on
// bits below chunk_bits join the diagonal pass before them in a chunked group, the others
// form one gathered group when their bits leave room for at least 2^3 contiguous
// amplitudes per copied segment.
void EulerProgram::plan_groups() {
  const auto n = static_cast<unsigned>(num_qubits_);
  chunk_bits_ = std::min(n, std::max(static_cast<unsigned>(execution_.cache_qubits), low_bits_));
  std::size_t buffer = 0;
  std::size_t i = 0;
  while (i < passes_.size()) {
    const Pass& p = passes_[i];
    if (p.kind == Pass::Kind::op) {
      groups_.push_back({Group::Kind::single, {i}, {}, 0, {}});
      ++i;
      continue;
    }
    Group low{Group::Kind::chunked, {}, {}, 0, {}};
    Group high{Group::Kind::gathered, {}, {}, 0, {}};
    if (p.kind != Pass::Kind::real) low.passes.push_back(i++);
    std::vector<unsigned> high_bits;
    for (; i < passes_.size() && passes_[i].kind == Pass::Kind::real; ++i) {
      // Every bit of its tiles, the AVX2 pair bit included, must lie inside the chunk.
      if (layouts_[i].zeros.back() < chunk_bits_) {
        low.passes.push_back(i);
      } else {
        high.passes.push_back(i);
        for (const unsigned b : passes_[i].bits) add_bit(high_bits, b);
      }
    }
    groups_.push_back(std::move(low));
    if (high.passes.empty()) continue;
    // The chunk: the high passes' bits and the lowest bits below them up to chunk_bits.
    unsigned c = 0;
    while (c < n && high_bits.size() + 1 <= chunk_bits_ && !contains(high_bits, c)) {
      add_bit(high_bits, c);
      ++c;
    }
    if (c < 3) {
      for (const std::size_t j : high.passes)
        groups_.push_back({Group::Kind::single, {j}, {}, 0, {}});
      continue;
    }
    high.bits = high_bits;
    high.contiguous_bits = c;
    const auto local = static_cast<unsigned>(high.bits.size());
    for (const std::size_t j : high.passes) {
      std::vector<unsigned> bits;
      for (const unsigned b : passes_[j].bits)
        bits.push_back(static_cast<unsigned>(std::find(high.bits.begin(), high.bits.end(), b) -
                                             high.bits.begin()));
      high.layouts.push_back(layout(bits, local));
    }
    buffer = std::max(buffer, std::size_t{2} << local);
    groups_.push_back(std::move(high));
  }
  buffers_.assign(buffer * static_cast<std::size_t>(execution_.threads), 0.0);
}

// ---- per run ---------------------------------------------------------------------------

cd EulerProgram::item_factor(const Circuit& circuit, const Item& item, std::uint64_t i,
                             std::span<const double> cos_half,
                             std::span<const double> sin_half) const noexcept {
  if (item.kind == Item::Kind::factor) return factors_[2 * item.index + ((i >> item.bit0) & 1)];
  return diagonal_factor(circuit.ops()[item.index], num_qubits_, i, cos_half[item.index],
                         sin_half[item.index]);
}

// High table: the items on high bits only; low tables: the items on low bits only
// (computed once into `scratch`), times the crossing items for each pattern σ of the cross
// bits. `skip_vectors` leaves out the initial vectors of the init pass (items 0…n−1).
void EulerProgram::fill_tables(const Circuit& circuit, const Pass& p, bool skip_vectors,
                               std::span<const double> cos_half, std::span<const double> sin_half,
                               double* high, double* lows, cd* scratch) const {
  const unsigned low = low_bits_;
  const std::uint64_t highs = std::uint64_t{1} << (static_cast<unsigned>(num_qubits_) - low);
  const std::uint64_t width = std::uint64_t{1} << low;
  const auto place = [&](std::uint32_t it) {  // 0 high, 1 low, 2 crossing, 3 skipped
    const Item& item = items_[it];
    if (skip_vectors && it < static_cast<std::uint32_t>(num_qubits_)) return 3;
    const bool h0 = item.bit0 >= low;
    if (item.bit1 < 0) return h0 ? 0 : 1;
    const bool h1 = static_cast<unsigned>(item.bit1) >= low;
    return h0 && h1 ? 0 : (!h0 && !h1 ? 1 : 2);
  };
  for (std::uint64_t h = 0; h < highs; ++h) {
    cd t(1.0, 0.0);
    for (const std::uint32_t it : p.items)
      if (place(it) == 0)
        t = cmul(t, item_factor(circuit, items_[it], h << low, cos_half, sin_half));
    high[2 * h] = t.real();
    high[2 * h + 1] = t.imag();
  }
  for (std::uint64_t l = 0; l < width; ++l) {
    cd t(1.0, 0.0);
    for (const std::uint32_t it : p.items)
      if (place(it) == 1) t = cmul(t, item_factor(circuit, items_[it], l, cos_half, sin_half));
    scratch[l] = t;
  }
  const std::uint64_t patterns = std::uint64_t{1} << p.cross_bits.size();
  for (std::uint64_t sigma = 0; sigma < patterns; ++sigma) {
    const std::uint64_t hb = spread(sigma, p.cross_bits);
    for (std::uint64_t l = 0; l < width; ++l) {
      cd t = scratch[l];
      for (const std::uint32_t it : p.items)
        if (place(it) == 2)
          t = cmul(t, item_factor(circuit, items_[it], hb | l, cos_half, sin_half));
      lows[2 * (sigma * width + l)] = t.real();
      lows[2 * (sigma * width + l) + 1] = t.imag();
    }
  }
}

void EulerProgram::prepare(const Circuit& circuit, std::span<const double> cos_half,
                           std::span<const double> sin_half) {
  const auto& ops = circuit.ops();
  const auto nq = static_cast<std::size_t>(num_qubits_);
  std::copy(cos_half.begin(), cos_half.end(), cos_.begin());  // for backward()
  std::copy(sin_half.begin(), sin_half.end(), sin_.begin());
  for (std::size_t q = 0; q < nq; ++q) {
    factors_[2 * q] = cd(1.0, 0.0);
    factors_[2 * q + 1] = cd(0.0, 0.0);
  }
  // U of every run, column by column with the simulator's kernels on a 1-qubit vector.
  for (const Run& r : runs_) {
    alignas(16) double u[8] = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
    for (const std::uint32_t g : r.ops) {
      kernels::apply_gate(u, 2, ops[g].gate, 0, 0, cos_half[g], sin_half[g]);
      kernels::apply_gate(u + 4, 2, ops[g].gate, 0, 0, cos_half[g], sin_half[g]);
    }
    const cd u00(u[0], u[1]), u10(u[2], u[3]), u01(u[4], u[5]), u11(u[6], u[7]);
    if (r.leading) {  // U|0>
      factors_[2 * r.before] = u00;
      factors_[2 * r.before + 1] = u10;
    } else if (r.diagonal) {
      factors_[2 * r.before] = u00;
      factors_[2 * r.before + 1] = u11;
    } else {
      // U = diag(a0, a1)·Ry(β)·diag(1, b1) with cos(β/2) = |u00|, sin(β/2) = |u10|:
      // a0 = u00/c, a1 = u10/s (a free phase when c or s is 0), and b1 from the larger
      // of c and s (≥ 1/√2), so every factor keeps full relative precision.
      const double c = std::abs(u00), s = std::abs(u10);
      const cd a0 = c > 0.0 ? u00 / c : cd(1.0, 0.0);
      const cd a1 = s > 0.0 ? u10 / s : cd(1.0, 0.0);
      const cd b1 = c >= s ? u11 / (a1 * c) : -u01 / (a0 * s);
      factors_[2 * r.before] = cd(1.0, 0.0);
      factors_[2 * r.before + 1] = b1;
      rotations_[2 * r.rotation] = c;
      rotations_[2 * r.rotation + 1] = s;
      factors_[2 * r.after] = a0;
      factors_[2 * r.after + 1] = a1;
    }
  }
  for (std::size_t pi = 0; pi < passes_.size(); ++pi) {
    const Pass& p = passes_[pi];
    if (p.kind == Pass::Kind::init || p.kind == Pass::Kind::diagonal) {
      fill_tables(circuit, p, false, cos_half, sin_half, tables_.data() + tables_at_[pi].high,
                  tables_.data() + tables_at_[pi].low, scratch_.data());
    } else if (p.kind == Pass::Kind::real) {
      // ⊗ Ry(β) over the block's bits: M[r][c] = Π_j R_j[r_j][c_j], R = [[c, −s], [s, c]].
      const std::size_t kb = p.bits.size();
      const std::size_t d = std::size_t{1} << kb;
      double cs[2 * max_fusion_qubits];
      for (const std::uint32_t it : p.items) {
        const auto j = static_cast<std::size_t>(
            std::find(p.bits.begin(), p.bits.end(), items_[it].bit0) - p.bits.begin());
        cs[2 * j] = rotations_[2 * items_[it].index];
        cs[2 * j + 1] = rotations_[2 * items_[it].index + 1];
      }
      double* m = matrices_.data() + matrix_at_[pi];
      for (std::size_t r = 0; r < d; ++r) {
        for (std::size_t c = 0; c < d; ++c) {
          double v = 1.0;
          for (std::size_t j = 0; j < kb; ++j) {
            const std::size_t rj = (r >> j) & 1, cj = (c >> j) & 1;
            const double cj_ = cs[2 * j], sj = cs[2 * j + 1];
            v *= rj == cj ? cj_ : (rj ? sj : -sj);
          }
          m[r * d + c] = v;
        }
      }
      std::copy(cs, cs + 2 * kb, m + d * d);
    }
  }
}

void EulerProgram::threaded(std::uint64_t count,
                            const std::function<void(std::uint64_t, std::uint64_t)>& body) const {
  const bool parallel = execution_.threads > 1 && num_qubits_ >= execution_.thread_min_qubits;
  if (!parallel || count < 2) {
    body(0, count);
    return;
  }
  const auto c = std::min<std::uint64_t>(static_cast<std::uint64_t>(execution_.threads), count);
  parallel_for(static_cast<std::size_t>(c), execution_.threads,
               [&](std::size_t i, int) { body(count * i / c, count * (i + 1) / c); });
}

void EulerProgram::run_real(std::size_t pass, const Layout& l, double* a, std::uint64_t t0,
                            std::uint64_t t1) const noexcept {
  const int k = static_cast<int>(passes_[pass].bits.size());
  const double* m = matrices_.data() + matrix_at_[pass];
  const std::uint64_t* off = l.off.data();
  const unsigned* z = l.zeros.data();
#ifdef PQRL_FUSED_AVX2
  if (l.avx2) {
    const std::uint64_t pair = l.pair;
    const double* cs = m + (std::size_t{1} << (2 * k));
#define PQRL_REAL_CASE(K)                                           \
  l.contiguous ? product_avx2<K, true>(a, off, pair, cs, z, t0, t1) \
               : product_avx2<K, false>(a, off, pair, cs, z, t0, t1)
    switch (k) {
      case 1:
        PQRL_REAL_CASE(1);
        break;
      case 2:
        PQRL_REAL_CASE(2);
        break;
      case 3:
        PQRL_REAL_CASE(3);
        break;
      default:
        PQRL_REAL_CASE(4);
        break;
    }
#undef PQRL_REAL_CASE
    return;
  }
#endif
  switch (k) {
    case 1:
      real_portable<1>(a, off, m, z, t0, t1);
      break;
    case 2:
      real_portable<2>(a, off, m, z, t0, t1);
      break;
    case 3:
      real_portable<3>(a, off, m, z, t0, t1);
      break;
    default:
      real_portable<4>(a, off, m, z, t0, t1);
      break;
  }
}

void EulerProgram::run_diagonal(std::size_t pass, double* a, std::uint64_t h0,
                                std::uint64_t h1) const noexcept {
  const Pass& p = passes_[pass];
  const double* high = tables_.data() + tables_at_[pass].high;
  const double* lows = tables_.data() + tables_at_[pass].low;
  const bool write = p.kind == Pass::Kind::init;
#ifdef PQRL_FUSED_AVX2
  if (avx2_) {
    write ? detail::diagonal_avx2<detail::DiagonalMode::write>(a, low_bits_, high, lows,
                                                               p.cross_bits, h0, h1)
          : detail::diagonal_avx2<detail::DiagonalMode::multiply>(a, low_bits_, high, lows,
                                                                  p.cross_bits, h0, h1);
    return;
  }
#endif
  write ? detail::diagonal_portable<detail::DiagonalMode::write>(a, low_bits_, high, lows,
                                                                 p.cross_bits, h0, h1)
        : detail::diagonal_portable<detail::DiagonalMode::multiply>(a, low_bits_, high, lows,
                                                                    p.cross_bits, h0, h1);
}

void EulerProgram::apply(const Circuit& circuit, double* a) const {
  const int n = num_qubits_;
  const std::uint64_t dim = std::uint64_t{1} << n;
  for (const Group& g : groups_) {
    switch (g.kind) {
      case Group::Kind::single: {
        const std::size_t pi = g.passes.front();
        const Pass& p = passes_[pi];
        if (p.kind == Pass::Kind::op) {
          // Only non-diagonal two-qubit gates without an angle (cnot) come here.
          const Op& op = circuit.ops()[p.items.front()];
          kernels::apply_gate(a, dim, op.gate, bit_of(n, op.qubit0), bit_of(n, op.qubit1), 1.0,
                              0.0);
        } else {
          threaded(layouts_[pi].tiles, [&](std::uint64_t t0, std::uint64_t t1) {
            run_real(pi, layouts_[pi], a, t0, t1);
          });
        }
        break;
      }
      case Group::Kind::chunked: {
        // Every pass of the group on one chunk of 2^chunk_bits amplitudes, then the next.
        const unsigned cb = chunk_bits_;
        const std::uint64_t rows = std::uint64_t{1} << (cb - low_bits_);  // diagonal rows per chunk
        threaded(dim >> cb, [&](std::uint64_t c0, std::uint64_t c1) {
          for (std::uint64_t c = c0; c < c1; ++c) {
            double* chunk = a + 2 * (c << cb);
            for (const std::size_t pi : g.passes) {
              if (passes_[pi].kind == Pass::Kind::real) {
                const Layout& l = layouts_[pi];
                run_real(pi, l, chunk, 0, l.tiles >> (static_cast<unsigned>(n) - cb));
              } else {
                run_diagonal(pi, a, c * rows, (c + 1) * rows);
              }
            }
          }
        });
        break;
      }
      case Group::Kind::gathered: {
        // Chunks of the bits g.bits: 2^(|bits| − c) segments of 2^c contiguous amplitudes.
        const auto local = static_cast<unsigned>(g.bits.size());
        const unsigned c = g.contiguous_bits;
        const std::vector<unsigned> far(g.bits.begin() + c, g.bits.end());
        const std::uint64_t segments = std::uint64_t{1} << (local - c);
        const std::size_t seg = std::size_t{2} << c;  // doubles per segment
        const std::uint64_t chunks = dim >> local;
        const std::uint64_t slices =
            execution_.threads > 1 && n >= execution_.thread_min_qubits
                ? std::min<std::uint64_t>(static_cast<std::uint64_t>(execution_.threads), chunks)
                : 1;
        const auto body = [&](std::size_t slice, int) {
          double* buf = buffers_.data() + slice * (std::size_t{2} << local);
          for (std::uint64_t o = chunks * slice / slices; o < chunks * (slice + 1) / slices; ++o) {
            const std::uint64_t base = insert_zeros(o, g.bits.data(), static_cast<int>(local));
            for (std::uint64_t u = 0; u < segments; ++u)
              std::copy_n(a + 2 * (base + spread(u, far)), seg, buf + u * seg);
            for (std::size_t j = 0; j < g.passes.size(); ++j)
              run_real(g.passes[j], g.layouts[j], buf, 0, g.layouts[j].tiles);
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
