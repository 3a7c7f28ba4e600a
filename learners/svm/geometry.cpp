#include "pqrl/learners/svm/geometry.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace pqrl::learners::svm {

using dlp::BigInt;

long bits_of_order(const BigInt& order) {
  if (order < 2)
    throw std::invalid_argument(fmt::format("bits_of_order: order {} < 2", dlp::to_string(order)));
  // ceil(log2 N) = NumBits(N - 1).
  return NTL::NumBits(order - 1);
}

long k_from_t(long n, double t) {
  if (n < 2) throw std::invalid_argument(fmt::format("k_from_t: n {} < 2", n));
  if (!std::isfinite(t) || t < 0.0)
    throw std::invalid_argument(fmt::format("k_from_t: t {} is not a finite value >= 0", t));
  const double raw =
      std::floor(static_cast<double>(n) - t * std::log2(static_cast<double>(n)) + 1e-12);
  return raw < 1.0 ? 1 : static_cast<long>(raw);
}

BigInt cyclic_intersection(const BigInt& a, const BigInt& la, const BigInt& b, const BigInt& lb,
                           const BigInt& N) {
  // Shift so that B = [0, lb); A = [d, d+la) with d < N lies inside [0, 2N), so it
  // meets B's two copies [0, lb) and [N, N+lb).
  BigInt d = a - b;
  if (d < 0) d += N;
  const BigInt a_end = d + la;
  BigInt total(0);
  // A ∩ [0, lb)
  const BigInt hi1 = a_end < lb ? a_end : lb;
  if (hi1 > d) total += hi1 - d;
  // A ∩ [N, N + lb): A starts below N, so the intersection is [N, min(a_end, N+lb)).
  const BigInt hi2 = a_end < N + lb ? a_end : N + lb;
  if (hi2 > N) total += hi2 - N;
  return total;
}

std::uint64_t cyclic_intersection(std::uint64_t a, std::uint64_t la, std::uint64_t b,
                                  std::uint64_t lb, std::uint64_t N) noexcept {
  const std::uint64_t d = a >= b ? a - b : a + (N - b);
  const std::uint64_t a_end = d + la;  // < 2N < 2^64
  std::uint64_t total = 0;
  const std::uint64_t hi1 = a_end < lb ? a_end : lb;
  if (hi1 > d) total += hi1 - d;
  const std::uint64_t hi2 = a_end < N + lb ? a_end : N + lb;
  if (hi2 > N) total += hi2 - N;
  return total;
}

QsvmGeometry::QsvmGeometry(BigInt order, long k)
    : order_(std::move(order)), n_(0), k_(k), delta_(0.0) {
  if (order_ < 4 || NTL::IsOdd(order_)) {
    throw std::invalid_argument(fmt::format(
        "quantum SVM: group order {} is not an even number >= 4", dlp::to_string(order_)));
  }
  n_ = bits_of_order(order_);
  if (k_ < 1) throw std::invalid_argument(fmt::format("quantum SVM: k {} < 1", k_));
  half_ = order_ / 2;
  feature_length_ = NTL::power2_ZZ(k_);
  if (feature_length_ > half_) {
    throw std::invalid_argument(
        fmt::format("quantum SVM: k {} too large: 2^k exceeds (p-1)/2 = {} (need k "
                    "<= n-2 = {})",
                    k_, dlp::to_string(half_), n_ - 2));
  }
  // m_k = ceil(sqrt(2^{2k-1})).
  const BigInt target = NTL::power2_ZZ(2 * k_ - 1);
  min_positive_ = NTL::SqrRoot(target);
  if (min_positive_ * min_positive_ < target) min_positive_ += 1;
  // Δ = 2^{k+1}/N, computed as a ratio of doubles with exponents kept apart so that
  // it stays exact to rounding for any size of N.
  const long shift = NTL::NumBits(order_) - 60 > 0 ? NTL::NumBits(order_) - 60 : 0;
  const double mantissa = NTL::conv<double>(order_ >> shift);
  delta_ = std::ldexp(1.0 / mantissa, static_cast<int>(k_ + 1 - shift));
}

BigInt QsvmGeometry::intersection(const BigInt& log_x, const BigInt& s_prime) const {
  return cyclic_intersection(log_x % order_, feature_length_, s_prime % order_, half_, order_);
}

double QsvmGeometry::overlap_of_intersection(const BigInt& intersection) const {
  // (|I|/2^k)² Δ, with |I|/2^k ∈ [0, 1] computed from the top bits of |I|.
  if (NTL::IsZero(intersection)) return 0.0;
  const long bits = NTL::NumBits(intersection);
  const long shift = bits > 60 ? bits - 60 : 0;
  const double ratio =
      std::ldexp(NTL::conv<double>(intersection >> shift), static_cast<int>(shift - k_));
  return delta_ * ratio * ratio;
}

double QsvmGeometry::overlap(const BigInt& log_x, const BigInt& s_prime) const {
  return overlap_of_intersection(intersection(log_x, s_prime));
}

int QsvmGeometry::noiseless_label(const BigInt& log_x, const BigInt& s_prime) const {
  return positive(intersection(log_x, s_prime)) ? +1 : -1;
}

BigInt QsvmGeometry::positive_start(const BigInt& s_prime) const {
  // d = log x - s' ∈ [N - (2^k - m_k), N) ∪ [0, N/2 - m_k] gives h = +1.
  BigInt start = (s_prime % order_) - (feature_length_ - min_positive_);
  if (start < 0) start += order_;
  return start;
}

BigInt QsvmGeometry::positive_length() const {
  return half_ + feature_length_ - 2 * min_positive_ + 1;
}

double QsvmGeometry::noiseless_accuracy(const BigInt& s_prime, const BigInt& s) const {
  const BigInt len_h = positive_length();
  const BigInt common =
      cyclic_intersection(positive_start(s_prime), len_h, s % order_, half_, order_);
  // |A Δ B| = |A| + |B| - 2|A ∩ B|.
  const BigInt mismatches = len_h + half_ - 2 * common;
  const long shift = NTL::NumBits(order_) > 60 ? NTL::NumBits(order_) - 60 : 0;
  return 1.0 - NTL::conv<double>(mismatches >> shift) / NTL::conv<double>(order_ >> shift);
}

double cyclic_distance(const BigInt& a, const BigInt& b, const BigInt& N) {
  BigInt d = (a - b) % N;  // NTL's % has the sign of the divisor: d ∈ [0, N)
  if (2 * d > N) d = N - d;
  const long shift = NTL::NumBits(N) > 60 ? NTL::NumBits(N) - 60 : 0;
  return NTL::conv<double>(d >> shift) / NTL::conv<double>(N >> shift);
}

}  // namespace pqrl::learners::svm
