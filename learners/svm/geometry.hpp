#pragma once
/// \file
/// The geometry of the explicit quantum SVM of Appendix J in log space, where all
/// of it is intervals on the cycle Z_{p-1}:
///  - the feature state |φ(x)⟩ = 2^{-k/2} Σ_{i<2^k} |x·g^i⟩ (Eq. 17) is the uniform
///    superposition over the images of the interval [log x, log x + 2^k);
///  - the variational state |φ_{s'}⟩ = ((p-1)/2)^{-1/2} Σ_{i≤(p-3)/2} |g^{s'+i}⟩ (Eq. 18)
///    over the images of [s', s' + (p-1)/2);
///  - so |⟨φ(x)|φ_{s'}⟩|² = |I|² / (2^k (p-1)/2) = Δ·(|I|/2^k)², I the cyclic
///    intersection of the two intervals and Δ = 2^{k+1}/(p-1);
///  - the classifier h_{s'}(x) = +1 iff overlap/Δ ≥ 1/2 (Eq. 19) ⇔ 2|I|² ≥ 2^{2k},
///    decided here in exact integer arithmetic.
/// Everything is exact big-integer arithmetic, for any size of p.

#include <cstdint>

#include "pqrl/dlp/bigint.hpp"

namespace pqrl::learners::svm {

/// n = ceil(log2(order)) for the group order p-1 ≥ 2 (Appendix F's n).
long bits_of_order(const dlp::BigInt& order);

/// k = floor(n - t·log2 n), at least 1 (Appendix J). Throws std::invalid_argument
/// for n < 2 or t not finite or negative.
long k_from_t(long n, double t);

/// |[a, a+la) ∩ [b, b+lb)| on the cycle Z_N, for 0 ≤ a, b < N and 0 ≤ la, lb ≤ N
/// (unchecked: a kernel behind the checked QsvmGeometry).
dlp::BigInt cyclic_intersection(const dlp::BigInt& a, const dlp::BigInt& la, const dlp::BigInt& b,
                                const dlp::BigInt& lb, const dlp::BigInt& N);

/// The same for N < 2^63 in machine words (the fast path of training).
std::uint64_t cyclic_intersection(std::uint64_t a, std::uint64_t la, std::uint64_t b,
                                  std::uint64_t lb, std::uint64_t N) noexcept;

/// The SVM's intervals for one group order N = p-1 and one k.
class QsvmGeometry {
 public:
  /// Throws std::invalid_argument when N is odd or < 4, k < 1, or 2^k > N/2
  /// (then Δ > 1 and the feature interval no longer fits in a half; name the values).
  QsvmGeometry(dlp::BigInt order, long k);

  /// N = p-1.
  const dlp::BigInt& order() const { return order_; }
  /// n = ceil(log2 N).
  long n() const { return n_; }
  long k() const { return k_; }
  /// 2^k, the length of the feature interval.
  const dlp::BigInt& feature_length() const { return feature_length_; }
  /// N/2, the length of the variational interval (and of f_s's +1 set).
  const dlp::BigInt& half() const { return half_; }
  /// Δ = 2^{k+1}/N.
  double delta() const { return delta_; }
  /// m_k = ceil(2^k/√2): the smallest |I| with 2|I|² ≥ 2^{2k} (h = +1).
  const dlp::BigInt& min_positive_intersection() const { return min_positive_; }

  /// |I| for the feature state of log_g x = `log_x` and the variational state of
  /// `s_prime`, both reduced mod N first.
  dlp::BigInt intersection(const dlp::BigInt& log_x, const dlp::BigInt& s_prime) const;
  /// Δ·(|I|/2^k)², the squared overlap for a given |I| ∈ [0, 2^k].
  double overlap_of_intersection(const dlp::BigInt& intersection) const;
  /// |⟨φ(x)|φ_{s'}⟩|² from the logs.
  double overlap(const dlp::BigInt& log_x, const dlp::BigInt& s_prime) const;
  /// True iff 2|I|² ≥ 2^{2k}, i.e. the noiseless classifier says +1.
  bool positive(const dlp::BigInt& intersection) const { return intersection >= min_positive_; }
  /// h_{s'}(x) ∈ {+1, -1} (Eq. 19, noiseless).
  int noiseless_label(const dlp::BigInt& log_x, const dlp::BigInt& s_prime) const;

  /// The +1 set of h_{s'} is the cyclic interval of logs starting here ...
  dlp::BigInt positive_start(const dlp::BigInt& s_prime) const;
  /// ... of this length: N/2 + 2^k - 2m_k + 1.
  dlp::BigInt positive_length() const;
  /// Exact accuracy Pr_x[h_{s'}(x) = f_s(x)] of the noiseless classifier against
  /// the concept f_s (+1 iff log x ∈ [s, s + N/2)), by interval arithmetic.
  double noiseless_accuracy(const dlp::BigInt& s_prime, const dlp::BigInt& s) const;

 private:
  dlp::BigInt order_;
  long n_;
  long k_;
  dlp::BigInt feature_length_;
  dlp::BigInt half_;
  dlp::BigInt min_positive_;
  double delta_;
};

/// Cyclic distance min(|a-b|, N-|a-b|)/N ∈ [0, 1/2] of two logs (the |s'-s|/(p-1) of Lemma 8).
double cyclic_distance(const dlp::BigInt& a, const dlp::BigInt& b, const dlp::BigInt& N);

}  // namespace pqrl::learners::svm
