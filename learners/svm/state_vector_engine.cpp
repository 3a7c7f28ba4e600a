#include "pqrl/learners/svm/state_vector_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pqrl/learners/svm/geometry.hpp"

namespace pqrl::learners::svm {

namespace {
// Both Eq. (17) and Eq. (18) are uniform superpositions over a run
// start, start·g, …, start·g^(length−1) mod p; basis states sorted for the overlap merge.
SparseState uniform_run(std::uint64_t start, std::uint64_t length, std::uint64_t g,
                        std::uint64_t p) {
  SparseState state;
  state.basis.reserve(length);
  std::uint64_t z = start;
  for (std::uint64_t i = 0; i < length; ++i) {
    state.basis.push_back(z);
    z = z * g % p;
  }
  std::sort(state.basis.begin(), state.basis.end());
  state.amplitude.assign(length, 1.0 / std::sqrt(static_cast<double>(length)));
  return state;
}
}  // namespace

using dlp::BigInt;

double SparseState::norm_squared() const {
  double s = 0.0;
  for (double a : amplitude) s += a * a;
  return s;
}

double inner_product(const SparseState& a, const SparseState& b) {
  // Compensated (Kahan) sum: all products are equal for these states, so plain
  // summation would drift by ~count·ulp.
  double sum = 0.0, carry = 0.0;
  std::size_t i = 0, j = 0;
  while (i < a.basis.size() && j < b.basis.size()) {
    if (a.basis[i] < b.basis[j]) {
      ++i;
    } else if (b.basis[j] < a.basis[i]) {
      ++j;
    } else {
      const double y = a.amplitude[i] * b.amplitude[j] - carry;
      const double t = sum + y;
      carry = (t - sum) - y;
      sum = t;
      ++i;
      ++j;
    }
  }
  return sum;
}

std::uint64_t common_support(const SparseState& a, const SparseState& b) {
  std::uint64_t count = 0;
  std::size_t i = 0, j = 0;
  while (i < a.basis.size() && j < b.basis.size()) {
    if (a.basis[i] < b.basis[j]) {
      ++i;
    } else if (b.basis[j] < a.basis[i]) {
      ++j;
    } else {
      ++count;
      ++i;
      ++j;
    }
  }
  return count;
}

StateVectorEngine::StateVectorEngine(const BigInt& p, const BigInt& g, long k)
    : p_(0), g_(0), k_(k), n_(0) {
  if (p < 5 || NTL::NumBits(p - 1) > 21 || p - 1 > (1L << 20)) {
    throw std::invalid_argument(
        fmt::format("quantum SVM: p = {} outside [5, 2^20 + 1] (the "
                    "state-vector engine needs n <= 20)",
                    dlp::to_string(p)));
  }
  p_ = dlp::to_u64(p);
  if (g < 2 || g >= p) {
    throw std::invalid_argument(
        fmt::format("quantum SVM: g = {} outside [2, p-1]", dlp::to_string(g)));
  }
  g_ = dlp::to_u64(g);
  n_ = bits_of_order(p - 1);
  if (k < 1 || (std::uint64_t{1} << k) > (p_ - 1) / 2) {
    throw std::invalid_argument(fmt::format("quantum SVM: k {} outside [1, log2((p-1)/2)]", k));
  }
}

SparseState StateVectorEngine::feature_state(const BigInt& x) const {
  if (x < 1 || x >= p_) {
    throw std::invalid_argument(
        fmt::format("quantum SVM: x = {} outside [1, p-1]", dlp::to_string(x)));
  }
  return uniform_run(dlp::to_u64(x), std::uint64_t{1} << k_, g_, p_);
}

SparseState StateVectorEngine::variational_state(const BigInt& g_s_prime) const {
  if (g_s_prime < 1 || g_s_prime >= p_) {
    throw std::invalid_argument(
        fmt::format("quantum SVM: g^s' = {} outside [1, p-1]", dlp::to_string(g_s_prime)));
  }
  return uniform_run(dlp::to_u64(g_s_prime), (p_ - 1) / 2, g_, p_);
}

double StateVectorEngine::overlap(const BigInt& x, const BigInt& g_s_prime) const {
  const double amplitude = inner_product(feature_state(x), variational_state(g_s_prime));
  return amplitude * amplitude;
}

std::vector<bool> StateVectorEngine::variational_support(std::uint64_t g_s_prime) const {
  std::vector<bool> support(p_, false);
  std::uint64_t z = g_s_prime;
  for (std::uint64_t i = 0; i < (p_ - 1) / 2; ++i) {
    support[z] = true;
    z = z * g_ % p_;
  }
  return support;
}

std::uint64_t StateVectorEngine::common_support(std::uint64_t x,
                                                const std::vector<bool>& support) const {
  std::uint64_t count = 0;
  std::uint64_t z = x;
  for (std::uint64_t i = 0; i < (std::uint64_t{1} << k_); ++i) {
    count += support[z] ? 1 : 0;
    z = z * g_ % p_;
  }
  return count;
}

}  // namespace pqrl::learners::svm
