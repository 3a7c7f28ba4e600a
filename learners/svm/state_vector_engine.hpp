#pragma once
/// \file
/// The state-vector overlap engine: the feature state |φ(x)⟩ (Eq. 17) and the
/// variational state |φ_{s'}⟩ (Eq. 18) built as sparse vectors over the 2^n
/// computational basis states |z⟩, z ∈ [0, 2^n) (2^k and (p-1)/2 nonzero
/// amplitudes), and their inner product. For n ≤ 20 (p − 1 ≤ 2^20).
///
/// This engine needs no discrete log: |φ(x)⟩ is built from x and g by repeated
/// multiplication, and |φ_{s'}⟩ from the element g^{s'} (a training point x_j),
/// exactly as the circuit's input would be. It is the check of the analytic engine
/// (which needs log_g x from the SimulationOracle), and exponential in n.

#include <cstdint>
#include <vector>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::learners::svm {

/// A sparse state: sorted basis indices and their amplitudes.
struct SparseState {
  /// Basis indices z (sorted ascending, distinct).
  std::vector<std::uint64_t> basis;
  /// Amplitudes, one per basis index.
  std::vector<double> amplitude;
  /// Σ |amplitude|².
  double norm_squared() const;
};

/// ⟨a|b⟩ for real sparse states (merge of the two supports).
double inner_product(const SparseState& a, const SparseState& b);
/// Number of basis states in both supports.
std::uint64_t common_support(const SparseState& a, const SparseState& b);

/// Builds the states of one group (p, g) and one k.
class StateVectorEngine {
 public:
  /// Throws std::invalid_argument when p − 1 > 2^20, p < 5, g ∉ [2, p−1], k < 1 or
  /// 2^k > (p−1)/2 (naming the value). g is not checked to be a generator here
  /// (the callers hold a dlp::Group that did).
  StateVectorEngine(const dlp::BigInt& p, const dlp::BigInt& g, long k);

  std::uint64_t p() const { return p_; }
  std::uint64_t g() const { return g_; }
  long k() const { return k_; }
  /// n = ceil(log2(p-1)): the register has 2^n basis states.
  long num_qubits() const { return n_; }

  /// |φ(x)⟩ = 2^{-k/2} Σ_{i<2^k} |x·g^i mod p⟩ (Eq. 17); x ∈ [1, p−1] else std::invalid_argument.
  SparseState feature_state(const dlp::BigInt& x) const;
  /// |φ_{s'}⟩ = ((p−1)/2)^{-1/2} Σ_{i<(p−1)/2} |g^{s'}·g^i mod p⟩ (Eq. 18), from
  /// the element g^{s'} ∈ [1, p−1].
  SparseState variational_state(const dlp::BigInt& g_s_prime) const;
  /// |⟨φ(x)|φ_{s'}⟩|² through the two sparse vectors.
  double overlap(const dlp::BigInt& x, const dlp::BigInt& g_s_prime) const;

  /// The support of |φ_{s'}⟩ as a bitmap over [0, p) (for the training loop: then
  /// the common support of |φ(x)⟩ with it costs 2^k look-ups).
  std::vector<bool> variational_support(std::uint64_t g_s_prime) const;
  /// |supp φ(x) ∩ supp φ_{s'}| by walking x·g^i through the bitmap.
  std::uint64_t common_support(std::uint64_t x, const std::vector<bool>& support) const;

 private:
  std::uint64_t p_;
  std::uint64_t g_;
  long k_;
  long n_;
};

}  // namespace pqrl::learners::svm
