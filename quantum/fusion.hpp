#pragma once
/// \file
/// Gate fusion: fewer passes over the state, not faster passes. A FusionPlan groups the
/// ops of a Circuit into blocks, once per circuit structure; a FusedProgram recomputes
/// only the small block matrices and diagonal tables from the bound angles on every run
/// and applies each block in one sweep over the state.
///
/// Two kinds of block:
/// - dense: the product of ops on at most k qubits, a 2^k × 2^k matrix applied tile by
///   tile (every op kind may join, diagonal ops on the block's qubits join for free);
/// - diagonal: a run of diagonal ops (rz, z, cz, rzz) on any qubits, applied as one
///   phase per amplitude D(i) = T_high[h] · T_low[σ(h)][l], where the index i = (h, l)
///   is split at bit `low_bits`: the tables are 2^(n/2) entries each, and ops crossing
///   the split select one of 2^|σ| low tables (|σ| ≤ max_cross_bits).
/// Ops commute past blocks on disjoint qubits, so an op joins the earliest block after
/// every block that touches its qubits (the qsim/Qulacs fusers do the same).
///
/// Results equal the op-by-op simulator to rounding (1e-12 in the tests), not bit for bit:
/// a block sums its products in another order. The op-by-op path stays the default.

#include <Eigen/Core>

#include <complex>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "pqrl/quantum/circuit.hpp"

namespace pqrl::quantum {

/// Largest dense block (qubits) a plan accepts.
constexpr int max_fusion_qubits = 4;
/// Largest number of high bits the ops of one diagonal block may couple to low bits.
constexpr int max_cross_bits = 4;

/// One pass of a fused circuit.
struct FusedBlock {
  /// Dense k-qubit matrix or diagonal phase.
  enum class Kind : std::uint8_t { dense, diagonal };
  Kind kind = Kind::dense;
  /// Dense: the block's bit positions (see bit_of()), ascending; local bit j of the block
  /// matrix is bit bits[j] of the index. Diagonal: every bit an op of the block touches.
  std::vector<unsigned> bits;
  /// Diagonal: the bits ≥ low_bits that ops of the block couple to bits < low_bits, ascending.
  std::vector<unsigned> cross_bits;
  /// Circuit op indices, in application order.
  std::vector<std::uint32_t> ops;
};

/// True for the ops that are diagonal in the computational basis (rz, z, cz, rzz).
constexpr bool is_diagonal(Gate gate) noexcept {
  return gate == Gate::rz || gate == Gate::z || gate == Gate::cz || gate == Gate::rzz;
}

/// The blocks of a circuit, built once from its structure (no angle values).
class FusionPlan {
 public:
  /// Groups the ops of `circuit` into dense blocks of at most `max_block_qubits` qubits
  /// and diagonal runs; throws std::invalid_argument outside [1, max_fusion_qubits].
  FusionPlan(const Circuit& circuit, int max_block_qubits);

  /// The passes in application order.
  const std::vector<FusedBlock>& blocks() const noexcept { return blocks_; }
  /// k, the largest dense block.
  int max_block_qubits() const noexcept { return max_block_qubits_; }
  /// Number of qubits of the circuit.
  int num_qubits() const noexcept { return num_qubits_; }
  /// Where diagonal blocks split an index into (high, low) parts: (n + 1) / 2.
  unsigned low_bits() const noexcept { return low_bits_; }

 private:
  int num_qubits_;
  int max_block_qubits_;
  unsigned low_bits_;
  std::vector<FusedBlock> blocks_;
};

/// Execution settings of a FusedProgram.
struct FusedExecution {
  /// Threads (the core pool) for circuits of at least `thread_min_qubits` qubits.
  int threads = 1;
  /// Below this size one thread is faster than starting workers for every pass.
  int thread_min_qubits = 16;
  /// Use the AVX2/FMA kernels when the processor has them (false: the portable kernels).
  bool simd = true;
  /// The Euler forward pass's cache blocking: chunks of 2^cache_qubits amplitudes
  /// (2^14 = 256 KiB, half a typical L2), at least ⌈n/2⌉; smaller values test the
  /// blocking on small circuits.
  int cache_qubits = 14;
};

/// A FusionPlan with its per-run workspace: the block matrices and diagonal tables,
/// recomputed from bound sin/cos on every run (no allocation after construction).
class FusedProgram {
 public:
  /// Plans `circuit` with dense blocks of at most `max_block_qubits` qubits.
  FusedProgram(const Circuit& circuit, int max_block_qubits, FusedExecution execution = {});

  /// The plan.
  const FusionPlan& plan() const noexcept { return plan_; }
  /// The execution settings.
  const FusedExecution& execution() const noexcept { return execution_; }

  /// Recomputes every block from cos_half/sin_half (per op, as Simulator binds them).
  void prepare(const Circuit& circuit, std::span<const double> cos_half,
               std::span<const double> sin_half);
  /// Applies the prepared blocks to 2^n interleaved amplitudes (16-byte aligned).
  void apply(double* amplitudes) const;
  /// Backward adjoint pass over the prepared blocks: `phi` = the final state, `lambda` =
  /// M|ψ>; writes ∂<M>/∂θ_k into per_op[k] for every trainable op k (others untouched),
  /// walking back no further than the block holding the first trainable op.
  /// Uses this program's workspace: one backward pass at a time per program.
  void backward(const Circuit& circuit, double* phi, double* lambda,
                std::span<double> per_op) const;

 private:
  struct DenseData {
    std::size_t matrix;                  // offset into matrices_ (2 · 4^k doubles, column-major)
    std::vector<std::uint64_t> offsets;  // amplitude offset of each local index
  };
  struct DiagonalData {
    std::size_t high, low;  // offsets into tables_ (interleaved complex)
  };
  void threaded(std::uint64_t count, const std::function<void(std::uint64_t, std::uint64_t)>& body,
                int chunks) const;
  void apply_dense(const FusedBlock& block, const DenseData& data, const double* matrix,
                   double* a) const;
  void apply_diagonal(const FusedBlock& block, const DiagonalData& data, double* a,
                      bool conjugate) const;
  void backward_dense(const Circuit& circuit, std::size_t b, double* phi, double* lambda,
                      std::span<double> per_op) const;
  void backward_diagonal(const Circuit& circuit, std::size_t b, double* phi, double* lambda,
                         std::span<double> per_op) const;

  FusionPlan plan_;
  FusedExecution execution_;
  bool avx2_;
  std::vector<DenseData> dense_;        // per block (empty offsets for diagonal blocks)
  std::vector<DiagonalData> diagonal_;  // per block
  std::vector<double> matrices_, tables_;
  // Backward workspace: per-chunk reduction buffers and small matrices.
  using Small =
      Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 16, 16>;
  mutable std::vector<double> reduce_;
  mutable Small y_, gate_, tmp_, pauli_;
  std::vector<double> cos_, sin_;  // the angles of the last prepare(), for the backward pass
};

}  // namespace pqrl::quantum
