#pragma once
/// \file
/// The Euler forward pass: fewer floating-point operations per pass, not only fewer
/// passes. Every run of one-qubit gates on a qubit (the gates between two two-qubit gates
/// on it) multiplies to a 2×2 unitary U, and U = diag(a)·Ry(β)·diag(b) for some β and
/// diagonal a, b (an Euler decomposition, recomputed from the bound angles every run).
/// The diagonal factors join the diagonal passes around the run (with rz, z, cz and
/// rzz), which leaves only real Ry rotations to the blocks: a block of k of them is
/// applied as k in-register rotations per tile, k multiply-adds per amplitude against
/// 2^k complex ones for a dense k-qubit block. The runs before any two-qubit gate act
/// on |0…0> as a product state, which the first pass writes directly (merged with the
/// first diagonal run), instead of starting from |0…0> and applying them.
///
/// Passes, in order: the first writes ψ(i) = H[h]·L[σ(h)][l] (i = (h, l) split at bit
/// ⌈n/2⌉ as in FusionPlan's diagonal runs); then real blocks (⊗ Ry(β_q) on at most k
/// qubits), diagonal passes (one phase per amplitude from the same two-table form), and
/// any other two-qubit gate (cnot) as its own op-by-op pass. Passes are applied in cache
/// chunks (see FusedExecution::cache_qubits): a diagonal pass and the real blocks on low
/// bits after it chunk by chunk, the real blocks on high bits on gathered chunks. Results equal the
/// op-by-op simulator to rounding (1e-12 in the tests), not bit for bit; the op-by-op path stays
/// the default. backward() is the adjoint pass over the same passes (see there).

#include <complex>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/fusion.hpp"

namespace pqrl::quantum {

/// A circuit as Euler passes, planned once per circuit structure; prepare() recomputes
/// the Euler angles, block matrices and diagonal tables from bound sin/cos (no allocation).
class EulerProgram {
 public:
  /// One pass over the state.
  struct Pass {
    /// The product-state write (first pass only), a phase pass, a real block, an op.
    enum class Kind : std::uint8_t { init, diagonal, real, op };
    Kind kind = Kind::diagonal;
    /// Real: the block's bit positions, ascending. Diagonal/init: every bit touched.
    std::vector<unsigned> bits;
    /// Diagonal/init: the bits ≥ low_bits coupled to bits < low_bits, ascending.
    std::vector<unsigned> cross_bits;
    /// Items (see items()) in application order; for Kind::op the circuit op index.
    std::vector<std::uint32_t> items;
  };

  /// Plans `circuit` with real blocks of at most `max_block_qubits` qubits (2…4, else
  /// std::invalid_argument); threads as `execution` says (results do not depend on them).
  EulerProgram(const Circuit& circuit, int max_block_qubits, FusedExecution execution = {});

  /// The passes in application order.
  const std::vector<Pass>& passes() const noexcept { return passes_; }
  /// Where phase passes split an index into (high, low) parts: (n + 1) / 2.
  unsigned low_bits() const noexcept { return low_bits_; }

  /// Recomputes every run's decomposition and every pass from cos_half/sin_half (per
  /// op, as Simulator binds them).
  void prepare(const Circuit& circuit, std::span<const double> cos_half,
               std::span<const double> sin_half);
  /// Writes U|0…0> into 2^n interleaved amplitudes (16-byte aligned); needs prepare().
  void apply(const Circuit& circuit, double* amplitudes) const;
  /// The adjoint pass over the passes of the last prepare(): `phi` = the state apply()
  /// wrote, `lambda` = M|ψ> (both 2^n interleaved amplitudes, 16-byte aligned, overwritten);
  /// writes ∂<M>/∂θ_k into per_op[k] for every trainable op k (others untouched). The passes
  /// are un-applied in reverse, in the cache chunks of apply() (the gathered ones in place,
  /// not copied): a real block by Ry(−β), a diagonal pass by conj(D). Derivatives come from the
  /// passes' own structure: a diagonal op's from Im(conj(λ)φ) summed into the pass's two tables, a
  /// run's from the 2×2 cross term of its qubit at its rotation (or, for a run before any two-qubit
  /// gate, from λ contracted with the product state), walked back through the run's gates. Sums run
  /// over fixed slices in a fixed order: the bits do not depend on the thread count. Uses
  /// this program's workspace: one backward pass at a time per program.
  void backward(const Circuit& circuit, double* phi, double* lambda,
                std::span<double> per_op) const;

  /// Single precision (euler_single.cpp): prepare(), then every table, rotation and block
  /// matrix rounded once to float for apply(circuit, float*). Planning and the per-run
  /// small tables stay in double, so both precisions run the same plan on the same angles.
  void prepare_single(const Circuit& circuit, std::span<const double> cos_half,
                      std::span<const double> sin_half);
  /// As apply(), on 2^n interleaved complex<float> amplitudes (no alignment needed), with
  /// the float tables of the last prepare_single(): the same passes, cache chunks and thread
  /// slices, 4 amplitudes per AVX2 register. No pass reduces, so the bits do not depend on
  /// the thread count.
  void apply(const Circuit& circuit, float* amplitudes) const;

 private:
  // What a pass multiplies or rotates by: a per-qubit diagonal (d0, d1) (slot of
  // factors_), a circuit op (rz, z, cz, rzz), or a real rotation (slot of rotations_).
  struct Item {
    enum class Kind : std::uint8_t { factor, op, rotation };
    Kind kind;
    std::uint32_t index;  // slot or op index
    unsigned bit0;
    int bit1;  // -1 for one-bit items
  };
  // A run of one-qubit ops on one qubit: its product U is an initial vector (leading
  // runs), a diagonal factor (all ops diagonal), or diag(a)·Ry(β)·diag(b).
  struct Run {
    std::vector<std::uint32_t> ops;
    unsigned bit;
    bool leading, diagonal;
    std::uint32_t before, rotation, after;  // slots: b (or the diagonal, or the vector), β, a
  };
  struct Tables {
    std::size_t high, low;  // offsets into tables_
  };
  // Where a real block's tiles sit in a vector of 2^dim_bits amplitudes: the block's bits
  // plus (AVX2) the lowest other bit f, whose two tiles share a register.
  struct Layout {
    std::vector<unsigned> zeros;     // ascending bits to insert into a tile index
    std::vector<std::uint64_t> off;  // amplitude offset of each local index
    std::uint64_t pair = 0;          // 2^f (AVX2)
    std::uint64_t tiles = 0;         // tile (pair) count
    bool avx2 = false, contiguous = false;
  };
  // Passes applied together, chunk by chunk, so the state crosses memory once for all of
  // them (cache blocking): `chunked` runs diagonal passes and real blocks on bits below
  // chunk_bits on each contiguous chunk of 2^chunk_bits amplitudes; `gathered` copies
  // the amplitudes of each chunk of bits `bits` (the lowest bits and the blocks' high
  // bits) into a buffer, applies the blocks there and copies them back; `single` is one
  // pass over the whole state.
  struct Group {
    enum class Kind : std::uint8_t { single, chunked, gathered };
    Kind kind = Kind::single;
    std::vector<std::size_t> passes;
    std::vector<unsigned> bits;    // gathered: the chunk's bits, ascending
    unsigned contiguous_bits = 0;  // gathered: bits [0, c) are in every chunk
    std::vector<Layout> layouts;   // gathered: per pass, in the buffer's local bits
  };
  Layout layout(const std::vector<unsigned>& bits, unsigned dim_bits) const;
  void run_real(std::size_t pass, const Layout& layout, double* a, std::uint64_t t0,
                std::uint64_t t1) const noexcept;
  void run_diagonal(std::size_t pass, double* a, std::uint64_t h0, std::uint64_t h1) const noexcept;
  void plan_groups();
  std::complex<double> item_factor(const Circuit& circuit, const Item& item, std::uint64_t i,
                                   std::span<const double> cos_half,
                                   std::span<const double> sin_half) const noexcept;
  void threaded(std::uint64_t count,
                const std::function<void(std::uint64_t, std::uint64_t)>& body) const;
  void fill_tables(const Circuit& circuit, const Pass& p, bool skip_vectors,
                   std::span<const double> cos_half, std::span<const double> sin_half, double* high,
                   double* lows, std::complex<double>* scratch) const;
  // Backward helpers (euler_backward.cpp).
  using SliceBody =
      std::function<void(std::size_t slice, int worker, std::uint64_t begin, std::uint64_t end)>;
  std::size_t sliced(std::uint64_t count, const SliceBody& body) const;
  void back_real(std::size_t pass, const Layout& layout, double* phi, double* lambda,
                 std::uint64_t t0, std::uint64_t t1, double* sums) const noexcept;
  void back_diagonal(std::size_t pass, double* phi, double* lambda, std::uint64_t h0,
                     std::uint64_t h1, double* w_low) const noexcept;
  void back_init(double* phi, double* lambda, std::uint64_t h0, std::uint64_t h1, double* w_low,
                 double* f) const noexcept;
  void prepare_back(const Circuit& circuit) const;
  void derivatives(const Circuit& circuit, std::size_t pass, std::size_t slices,
                   std::span<double> per_op) const;
  void walk_run(const Circuit& circuit, const Run& run, std::complex<double> k[4],
                std::span<double> per_op) const;

  int num_qubits_;
  unsigned low_bits_;
  FusedExecution execution_;
  bool avx2_;
  std::vector<Run> runs_;
  std::vector<Item> items_;
  std::vector<Pass> passes_;
  std::vector<Tables> tables_at_;       // per pass (diagonal/init)
  std::vector<std::size_t> matrix_at_;  // per pass (real): offset into matrices_
  std::vector<Layout> layouts_;         // per pass (real): over the whole state
  unsigned chunk_bits_;                 // a chunk of 2^chunk_bits amplitudes fits L2
  std::vector<Group> groups_;
  mutable std::vector<double> buffers_;        // gathered chunks, one per thread slice
  std::vector<std::complex<double>> factors_;  // two entries per factor slot
  std::vector<double> rotations_;              // (cos β/2, sin β/2) per rotation slot
  std::vector<double> tables_, matrices_;
  std::vector<std::complex<double>> scratch_;  // the low table without crossing items
  std::vector<double> cos_, sin_;              // per op, as the last prepare() got them
  // Backward plan: the run of each rotation slot, of each diagonal run's factor slot, and
  // each qubit's leading run (-1: none); the diagonal passes whose items need derivatives.
  std::vector<int> rotation_run_, factor_run_, leading_run_;
  std::vector<bool> needs_w_;
  // Backward workspace (mutable: backward() is const, as apply() is): per slice, the 2×2
  // cross-term sums (kz, kx, ky per rotation slot), the low w tables, the init pass's F
  // tables; per row the high w table and G; the init pass's tables without its initial
  // vectors (D), and conj(D·product) split into high and low parts.
  mutable std::vector<double> k_sums_, w_low_, w_high_, f_sums_, g_rows_;
  mutable std::vector<double> d_tables_, e_high_, q_low_;
  mutable std::vector<std::complex<double>> back_scratch_;
  std::size_t w_stride_ = 0, f_stride_ = 0;
  // Single precision (euler_single.cpp): where a real block's tiles sit when a register
  // holds 4 amplitudes, the block's bits plus the two lowest other bits f1 < f2 (mode:
  // 0 portable, 1 the 4 amplitudes contiguous, 2 two contiguous pairs, 3 four singles).
  struct SingleLayout {
    std::vector<unsigned> zeros;
    std::vector<std::uint64_t> off;
    std::uint64_t p1 = 0, p2 = 0, tiles = 0;
    int mode = 0;
  };
  SingleLayout single_layout(const std::vector<unsigned>& bits, unsigned dim_bits,
                             unsigned limit) const;
  void plan_single();
  void run_real_single(std::size_t pass, const SingleLayout& layout, float* a, std::uint64_t t0,
                       std::uint64_t t1) const noexcept;
  void run_diagonal_single(std::size_t pass, float* a, std::uint64_t h0,
                           std::uint64_t h1) const noexcept;
  std::vector<SingleLayout> single_layouts_;                // per pass (real), chunked or single
  std::vector<std::vector<SingleLayout>> single_gathered_;  // per group (gathered), per pass
  std::vector<float> single_tables_, single_matrices_;      // tables_, matrices_ rounded
  mutable std::vector<float> single_buffers_;               // gathered chunks, per thread slice
};

}  // namespace pqrl::quantum
