#pragma once
/// \file
/// BatchSimulator: one circuit on many inputs in one call (the episodes of a REINFORCE
/// batch, the training points of a kernel), for small circuits. The states are stored
/// amplitude-major and batch-minor in blocks of `lanes` inputs (re and im planes), so
/// every gate updates `lanes` independent states in one contiguous, vectorised inner
/// loop, and a block of states stays in the L1/L2 cache while all gates run.
/// Each state gets exactly the floating-point operations Simulator applies op by op
/// (same formulas, same order, no contraction), so state b equals the state a
/// Simulator gives for input row b bit for bit.

#include <complex>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "pqrl/quantum/circuit.hpp"
#include "pqrl/quantum/state_vector.hpp"

namespace pqrl::quantum {

/// Largest circuit a BatchSimulator accepts (a block of states is 2^n · lanes amplitudes).
constexpr int max_batch_qubits = 12;

/// Runs one circuit on a batch of inputs, vectorised across the batch.
class BatchSimulator {
 public:
  /// Inputs per vectorised block.
  static constexpr std::size_t lanes = 32;

  /// Takes the circuit; throws std::invalid_argument beyond max_batch_qubits qubits.
  explicit BatchSimulator(Circuit circuit);

  /// The circuit being simulated.
  const Circuit& circuit() const noexcept { return circuit_; }
  /// Binds the trainable parameters p (length circuit().num_parameters(), else
  /// std::invalid_argument).
  void bind_parameters(std::span<const double> parameters);
  /// Runs the circuit on every row of `inputs`: `batch` rows of circuit().input_dim()
  /// values, row-major. Throws std::invalid_argument on a size mismatch and
  /// std::logic_error when parameters are needed but were never bound. Allocates only
  /// when the batch grows.
  void run(std::span<const double> inputs, std::size_t batch);

  /// Number of states of the last run().
  std::size_t batch() const noexcept { return batch_; }
  /// Amplitude i of state b (unchecked).
  std::complex<double> amplitude(std::size_t b, std::uint64_t i) const noexcept {
    const std::size_t at = offset(b, i);
    return {re_[at], im_[at]};
  }
  /// Copies state b into `out` (a state of the circuit's size, else std::invalid_argument;
  /// std::out_of_range for b >= batch()).
  void state(std::size_t b, StateVector& out) const;
  /// <ψ_b|M|ψ_b> for every state, M = diag(diagonal) (length 2^n), summed in index order
  /// as expectation_diagonal() does; `out` has batch() entries. Throws std::invalid_argument
  /// on a size mismatch.
  void expectations(std::span<const double> diagonal, std::span<double> out) const;

  /// ∂<ψ_b|M|ψ_b>/∂p_k for every state b of the last run() and every parameter k, with
  /// M = diag(diagonal) (length 2^n): `gradients` holds batch() rows of
  /// circuit().num_parameters() values (row-major); `values` receives <M> per state
  /// (batch() entries, or empty to skip). Row b equals AdjointDifferentiator::gradient()
  /// on a Simulator run on input row b bit for bit. Throws std::invalid_argument on a
  /// size mismatch, std::logic_error when parameters were bound after the last run().
  void gradients(std::span<const double> diagonal, std::span<double> gradients,
                 std::span<double> values);
  /// As gradients(), with one observable per state: `diagonals` holds batch() rows of
  /// 2^n values, row b the diagonal of M_b (SOFTMAX-PQC's β(O_a - Σ π(a') O_a') per
  /// (s, a) row: one adjoint pass per state for any number of observables).
  void gradients_per_state(std::span<const double> diagonals, std::span<double> gradients,
                           std::span<double> values);

 private:
  std::size_t offset(std::size_t b, std::uint64_t i) const noexcept {
    return (b / lanes) * (dim_ * lanes) + i * lanes + b % lanes;
  }
  void run_block(std::size_t block);
  void check_gradient_sizes(std::size_t diagonal_size, std::size_t gradients_size,
                            std::size_t values_size) const;
  // The backward pass over every block; `diagonals` has a row of 2^n values per state
  // (per_state) or one row shared by all.
  void backward(std::span<const double> diagonals, bool per_state, std::span<double> gradients,
                std::span<double> values);

  Circuit circuit_;
  std::uint64_t dim_;
  std::vector<double> cos_, sin_;            // per op (parameter and constant angles)
  std::vector<double> lane_cos_, lane_sin_;  // per op × lane (encoding angles of one block)
  std::vector<double> parameters_, inputs_;
  std::vector<double> re_, im_;
  // The passes of the forward run (op, fused Ry·Rz pair), as Simulator::steps().
  std::vector<std::pair<std::uint32_t, bool>> steps_;
  std::vector<std::uint32_t> scaled_ops_;  // ops with encoding angles, in order
  // Encoding cos/sin of the last run, per block × scaled op × lane, for the backward pass
  // (recomputing them would cost a sin and a cos per encoding gate and input).
  std::vector<double> block_cos_, block_sin_;
  // Backward workspace of one block: φ, λ (re and im planes), M lane by lane, and the
  // angle derivative of every op lane by lane.
  std::vector<double> phi_re_, phi_im_, lam_re_, lam_im_, lane_m_, lane_d_;
  std::size_t batch_ = 0;
  bool parameters_bound_;
  bool parameters_since_run_ = false;  // bound after the last run(): no gradient
};

}  // namespace pqrl::quantum
