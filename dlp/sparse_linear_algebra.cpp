#include "pqrl/dlp/sparse_linear_algebra.hpp"

#include "pqrl/core/parallel.hpp"

#include <NTL/ZZ_pX.h>
#include <NTL/vec_ZZ_p.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <queue>
#include <stdexcept>
#include <string>

#include "pqrl/core/int128.hpp"
#include "pqrl/core/random.hpp"
#include "pqrl/dlp/montgomery.hpp"

namespace pqrl::dlp::detail {

namespace {

__extension__ typedef __int128 sint128;

// ---------------------------------------------------------------------------
// Arithmetic mod q: Montgomery form on one, two or three machine words for
// q < 2^64, 2^127, 2^191, NTL integers above. Rows have small integer coefficients, so a row times
// a vector is accumulated exactly and reduced once.

class WordField {
 public:
  using E = std::uint64_t;
  explicit WordField(const BigInt& q) : q_(to_u64(q)), m_(q_) {}
  E zero() const { return 0; }
  E one() const { return m_.one(); }
  E add(E a, E b) const {
    const E s = a + b;
    return (s < a || s >= q_) ? s - q_ : s;
  }
  E sub(E a, E b) const { return a >= b ? a - b : a + (q_ - b); }
  E neg(E a) const { return a == 0 ? 0 : q_ - a; }
  E mul(E a, E b) const { return m_.mul(a, b); }
  E inv(E a) const { return m_.pow(a, q_ - 2); }
  bool is_zero(E a) const { return a == 0; }
  E from_int(std::int64_t c) const {
    if (c >= 0) return m_.to_mont(static_cast<E>(c) % q_);
    const E r = static_cast<E>(-(c + 1)) % q_;  // −c − 1, safe for INT64_MIN
    return m_.to_mont(q_ - 1 - r);
  }
  E from_big(const BigInt& v) const { return m_.to_mont(to_u64(v % from_u64(q_))); }
  BigInt to_big(E a) const { return from_u64(m_.from_mont(a)); }
  E random(Rng& rng) const { return uniform_below(rng, q_); }
  // Σ c·x[col] over a row: exact in 128 bits (|c| < 2^24, x < 2^64, < 2^38 terms).
  E row_dot(const std::uint32_t* cols, const std::int32_t* coefs, std::size_t n,
            const std::vector<E>& x) const {
    sint128 acc = 0;
    for (std::size_t k = 0; k < n; ++k) acc += static_cast<sint128>(coefs[k]) * x[cols[k]];
    sint128 r = acc % static_cast<sint128>(q_);
    if (r < 0) r += q_;
    return static_cast<E>(r);
  }

 private:
  std::uint64_t q_;
  Montgomery m_;
};

// Montgomery arithmetic mod q < 2^127 with R = 2^128 on pairs of 64-bit limbs:
// the 65–127-bit q of 72–128-bit primes, about ten times faster than NTL integers.
class DoubleWordField {
 public:
  using E = uint128;
  explicit DoubleWordField(const BigInt& q) : q_(to128(q)) {
    uint128 inv = q_;  // correct to 3 bits for odd q; each Newton step doubles that
    for (int i = 0; i < 7; ++i) inv *= 2 - q_ * inv;
    neg_inv_ = -inv;
    const BigInt r = NTL::power2_ZZ(128) % q;
    r2_ = to128(NTL::MulMod(r, r, q));
    one_ = to128(r);
  }
  E zero() const { return 0; }
  E one() const { return one_; }
  E add(E a, E b) const {
    const E s = a + b;
    return s >= q_ ? s - q_ : s;
  }
  E sub(E a, E b) const { return a >= b ? a - b : a + (q_ - b); }
  E neg(E a) const { return a == 0 ? 0 : q_ - a; }
  E mul(E a, E b) const {
    uint128 hi, lo;
    mul_full(a, b, hi, lo);
    return redc(hi, lo);
  }
  E inv(E a) const {
    // a^(q−2) by square-and-multiply.
    E result = one_;
    E base = a;
    uint128 e = q_ - 2;
    while (e != 0) {
      if (e & 1) result = mul(result, base);
      base = mul(base, base);
      e >>= 1;
    }
    return result;
  }
  bool is_zero(E a) const { return a == 0; }
  E from_int(std::int64_t c) const {
    const uint128 magnitude = c >= 0 ? static_cast<uint128>(c) : static_cast<uint128>(-(c + 1)) + 1;
    const E m = mul(magnitude % q_, r2_);
    return c >= 0 ? m : neg(m);
  }
  E from_big(const BigInt& v) const { return mul(to128(v % from128(q_)), r2_); }
  BigInt to_big(E a) const { return from128(mul(a, 1)); }
  E random(Rng& rng) const { return to128(random_below(rng, from128(q_))); }
  E row_dot(const std::uint32_t* cols, const std::int32_t* coefs, std::size_t n,
            const std::vector<E>& x) const {
    // Σ c·x exactly as a 192-bit two's-complement sum (branch-free: a negative
    // term is added as its complement plus one), then REDC(|sum|)·R² = |sum| mod q
    // (valid while |sum| < q·R) and the sign applied.
    std::uint64_t a0 = 0, a1 = 0, a2 = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::int64_t c = coefs[k];
      const std::uint64_t mask = static_cast<std::uint64_t>(c >> 63);
      const std::uint64_t m = (static_cast<std::uint64_t>(c) ^ mask) - mask;  // |c|
      const uint128 v = x[cols[k]];
      const uint128 p0 = static_cast<uint128>(m) * static_cast<std::uint64_t>(v);
      const uint128 p1 = static_cast<uint128>(m) * static_cast<std::uint64_t>(v >> 64);
      const uint128 mid = (p0 >> 64) + static_cast<std::uint64_t>(p1);
      const std::uint64_t w0 = static_cast<std::uint64_t>(p0) ^ mask;
      const std::uint64_t w1 = static_cast<std::uint64_t>(mid) ^ mask;
      const std::uint64_t w2 =
          (static_cast<std::uint64_t>(mid >> 64) + static_cast<std::uint64_t>(p1 >> 64)) ^ mask;
      uint128 sum = static_cast<uint128>(a0) + w0 + (mask & 1);
      a0 = static_cast<std::uint64_t>(sum);
      sum = static_cast<uint128>(a1) + w1 + static_cast<std::uint64_t>(sum >> 64);
      a1 = static_cast<std::uint64_t>(sum);
      a2 += w2 + static_cast<std::uint64_t>(sum >> 64);
    }
    const bool negative = (a2 >> 63) != 0;
    if (negative) {  // two's-complement negation of the 192-bit value
      a0 = ~a0;
      a1 = ~a1;
      a2 = ~a2;
      uint128 sum = static_cast<uint128>(a0) + 1;
      a0 = static_cast<std::uint64_t>(sum);
      sum = static_cast<uint128>(a1) + static_cast<std::uint64_t>(sum >> 64);
      a1 = static_cast<std::uint64_t>(sum);
      a2 += static_cast<std::uint64_t>(sum >> 64);
    }
    const E magnitude = mul(redc(a2, (static_cast<uint128>(a1) << 64) | a0), r2_);
    return negative ? neg(magnitude) : magnitude;
  }

 private:
  static uint128 to128(const BigInt& x) {
    const BigInt hi = x >> 64;
    return (static_cast<uint128>(to_u64(hi)) << 64) | to_u64(x - (hi << 64));
  }
  static BigInt from128(uint128 v) {
    BigInt r = from_u64(static_cast<std::uint64_t>(v >> 64));
    r <<= 64;
    r += from_u64(static_cast<std::uint64_t>(v));
    return r;
  }
  static void mul_full(uint128 a, uint128 b, uint128& hi, uint128& lo) {
    const auto a0 = static_cast<std::uint64_t>(a), a1 = static_cast<std::uint64_t>(a >> 64);
    const auto b0 = static_cast<std::uint64_t>(b), b1 = static_cast<std::uint64_t>(b >> 64);
    const uint128 p00 = static_cast<uint128>(a0) * b0;
    const uint128 p01 = static_cast<uint128>(a0) * b1;
    const uint128 p10 = static_cast<uint128>(a1) * b0;
    const uint128 p11 = static_cast<uint128>(a1) * b1;
    const uint128 mid =
        (p00 >> 64) + static_cast<std::uint64_t>(p01) + static_cast<std::uint64_t>(p10);
    lo = (mid << 64) | static_cast<std::uint64_t>(p00);
    hi = p11 + (p01 >> 64) + (p10 >> 64) + (mid >> 64);
  }
  // (hi·2^128 + lo)·R^{-1} mod q for hi·2^128 + lo < q·R.
  E redc(uint128 hi, uint128 lo) const {
    const uint128 m = lo * neg_inv_;
    uint128 mq_hi, mq_lo;
    mul_full(m, q_, mq_hi, mq_lo);
    const uint128 carry = lo != 0 ? 1 : 0;  // lo + mq_lo ≡ 0 (mod 2^128)
    uint128 u = hi + mq_hi + carry;
    if (u >= q_) u -= q_;
    return u;
  }

  uint128 q_;
  uint128 neg_inv_ = 0;
  uint128 r2_ = 0;
  uint128 one_ = 0;
};

// Montgomery arithmetic mod odd q < 2^(64·N) with R = 2^(64·N) on N 64-bit limbs
// (CIOS with one spare word, so any odd q < R works): used with N = 3 for the
// 128–191-bit q of 129–192-bit primes, where NTL integers would cost a heap
// object and a call per operation.
template <std::size_t N>
class MultiWordField {
 public:
  using E = std::array<std::uint64_t, N>;
  explicit MultiWordField(const BigInt& q) : q_(to_limbs(q)) {
    std::uint64_t inv = q_[0];  // 3 bits for odd q; each Newton step doubles that
    for (int i = 0; i < 5; ++i) inv *= 2 - q_[0] * inv;
    neg_inv_ = -inv;
    const BigInt r = NTL::power2_ZZ(64 * static_cast<long>(N)) % q;
    one_ = to_limbs(r);
    r2_ = to_limbs(NTL::MulMod(r, r, q));
  }
  E zero() const { return E{}; }
  E one() const { return one_; }
  E add(const E& a, const E& b) const {
    E s;
    std::uint64_t carry = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const uint128 t = static_cast<uint128>(a[j]) + b[j] + carry;
      s[j] = static_cast<std::uint64_t>(t);
      carry = static_cast<std::uint64_t>(t >> 64);
    }
    if (carry != 0 || !less(s, q_)) subtract_in_place(s, q_);
    return s;
  }
  E sub(const E& a, const E& b) const {
    E d = a;
    if (subtract_in_place(d, b)) add_in_place(d, q_);  // borrow: wrap around by q
    return d;
  }
  E neg(const E& a) const { return is_zero(a) ? a : sub(q_, a); }
  E mul(const E& a, const E& b) const {
    std::uint64_t t[N + 2] = {};
    for (std::size_t i = 0; i < N; ++i) {
      std::uint64_t carry = 0;
      for (std::size_t j = 0; j < N; ++j) {
        const uint128 v = static_cast<uint128>(a[j]) * b[i] + t[j] + carry;
        t[j] = static_cast<std::uint64_t>(v);
        carry = static_cast<std::uint64_t>(v >> 64);
      }
      uint128 v = static_cast<uint128>(t[N]) + carry;
      t[N] = static_cast<std::uint64_t>(v);
      t[N + 1] = static_cast<std::uint64_t>(v >> 64);
      const std::uint64_t m = t[0] * neg_inv_;
      v = static_cast<uint128>(m) * q_[0] + t[0];
      carry = static_cast<std::uint64_t>(v >> 64);
      for (std::size_t j = 1; j < N; ++j) {
        v = static_cast<uint128>(m) * q_[j] + t[j] + carry;
        t[j - 1] = static_cast<std::uint64_t>(v);
        carry = static_cast<std::uint64_t>(v >> 64);
      }
      v = static_cast<uint128>(t[N]) + carry;
      t[N - 1] = static_cast<std::uint64_t>(v);
      t[N] = t[N + 1] + static_cast<std::uint64_t>(v >> 64);
    }
    E r;
    for (std::size_t j = 0; j < N; ++j) r[j] = t[j];
    if (t[N] != 0 || !less(r, q_)) subtract_in_place(r, q_);
    return r;
  }
  E inv(const E& a) const {
    // a^(q−2) by square-and-multiply.
    E e = q_;
    e[0] -= 2;  // q is odd and > 2, so no borrow
    E result = one_;
    E base = a;
    for (std::size_t j = 0; j < N; ++j) {
      for (int bit = 0; bit < 64; ++bit) {
        if ((e[j] >> bit) & 1) result = mul(result, base);
        base = mul(base, base);
      }
    }
    return result;
  }
  bool is_zero(const E& a) const {
    std::uint64_t any = 0;
    for (const std::uint64_t w : a) any |= w;
    return any == 0;
  }
  E from_int(std::int64_t c) const {
    const std::uint64_t magnitude =
        c >= 0 ? static_cast<std::uint64_t>(c) : static_cast<std::uint64_t>(-(c + 1)) + 1;
    E m{};
    m[0] = magnitude;
    if (!less(m, q_)) subtract_in_place(m, q_);  // only for q < 2^64, never used so
    m = mul(m, r2_);
    return c >= 0 ? m : neg(m);
  }
  E from_big(const BigInt& v) const { return mul(to_limbs(v % from_limbs(q_)), r2_); }
  BigInt to_big(const E& a) const {
    E unit{};
    unit[0] = 1;
    return from_limbs(mul(a, unit));
  }
  E random(Rng& rng) const { return to_limbs(random_below(rng, from_limbs(q_))); }
  // Σ c·x over a row: the positive and the negative terms are summed exactly in
  // N + 1 limbs each (|c| < 2^24, x < 2^(64N), < 2^38 terms), subtracted, and the
  // magnitude reduced by REDC(|sum|)·R² = |sum| mod q (valid while |sum| < q·R).
  E row_dot(const std::uint32_t* cols, const std::int32_t* coefs, std::size_t n,
            const std::vector<E>& x) const {
    std::uint64_t pos[N + 1] = {}, neg_sum[N + 1] = {};
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t c = coefs[k];
      std::uint64_t* acc = c >= 0 ? pos : neg_sum;
      const std::uint64_t m = c >= 0 ? static_cast<std::uint64_t>(c)
                                     : static_cast<std::uint64_t>(-static_cast<std::int64_t>(c));
      const E& v = x[cols[k]];
      std::uint64_t carry = 0;
      for (std::size_t j = 0; j < N; ++j) {
        const uint128 t = static_cast<uint128>(m) * v[j] + acc[j] + carry;
        acc[j] = static_cast<std::uint64_t>(t);
        carry = static_cast<std::uint64_t>(t >> 64);
      }
      acc[N] += carry;
    }
    // magnitude = |pos − neg|, negative when neg > pos.
    bool negative = false;
    for (std::size_t j = N + 1; j-- > 0;) {
      if (pos[j] != neg_sum[j]) {
        negative = neg_sum[j] > pos[j];
        break;
      }
    }
    const std::uint64_t* big = negative ? neg_sum : pos;
    const std::uint64_t* small = negative ? pos : neg_sum;
    std::uint64_t t[2 * N + 1] = {};
    std::uint64_t borrow = 0;
    for (std::size_t j = 0; j <= N; ++j) {
      const uint128 d = static_cast<uint128>(big[j]) - small[j] - borrow;
      t[j] = static_cast<std::uint64_t>(d);
      borrow = static_cast<std::uint64_t>(d >> 64) & 1;
    }
    const E magnitude = mul(redc(t), r2_);
    return negative ? neg(magnitude) : magnitude;
  }

 private:
  static E to_limbs(const BigInt& x) {
    E r{};
    BigInt rest = x;
    for (std::size_t j = 0; j < N; ++j) {
      r[j] = to_u64(NTL::trunc_ZZ(rest, 64));
      rest >>= 64;
    }
    return r;
  }
  static BigInt from_limbs(const E& a) {
    BigInt r(0);
    for (std::size_t j = N; j-- > 0;) {
      r <<= 64;
      r += from_u64(a[j]);
    }
    return r;
  }
  static bool less(const E& a, const E& b) {
    for (std::size_t j = N; j-- > 0;) {
      if (a[j] != b[j]) return a[j] < b[j];
    }
    return false;
  }
  // a −= b; returns the borrow out.
  static bool subtract_in_place(E& a, const E& b) {
    std::uint64_t borrow = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const uint128 d = static_cast<uint128>(a[j]) - b[j] - borrow;
      a[j] = static_cast<std::uint64_t>(d);
      borrow = static_cast<std::uint64_t>(d >> 64) & 1;
    }
    return borrow != 0;
  }
  static void add_in_place(E& a, const E& b) {
    std::uint64_t carry = 0;
    for (std::size_t j = 0; j < N; ++j) {
      const uint128 s = static_cast<uint128>(a[j]) + b[j] + carry;
      a[j] = static_cast<std::uint64_t>(s);
      carry = static_cast<std::uint64_t>(s >> 64);
    }
  }
  // T·R^{-1} mod q for T < q·R given in 2N + 1 limbs (the top one spare).
  E redc(std::uint64_t (&t)[2 * N + 1]) const {
    for (std::size_t i = 0; i < N; ++i) {
      const std::uint64_t m = t[i] * neg_inv_;
      std::uint64_t carry = 0;
      for (std::size_t j = 0; j < N; ++j) {
        const uint128 v = static_cast<uint128>(m) * q_[j] + t[i + j] + carry;
        t[i + j] = static_cast<std::uint64_t>(v);
        carry = static_cast<std::uint64_t>(v >> 64);
      }
      for (std::size_t k = i + N; carry != 0 && k < 2 * N + 1; ++k) {
        const uint128 v = static_cast<uint128>(t[k]) + carry;
        t[k] = static_cast<std::uint64_t>(v);
        carry = static_cast<std::uint64_t>(v >> 64);
      }
    }
    E r;
    for (std::size_t j = 0; j < N; ++j) r[j] = t[N + j];
    if (t[2 * N] != 0 || !less(r, q_)) subtract_in_place(r, q_);
    return r;
  }

  E q_;
  std::uint64_t neg_inv_ = 0;
  E r2_{};
  E one_{};
};

class BigField {
 public:
  using E = BigInt;
  explicit BigField(const BigInt& q) : q_(q) {}
  E zero() const { return BigInt(0); }
  E one() const { return BigInt(1); }
  E add(const E& a, const E& b) const { return NTL::AddMod(a, b, q_); }
  E sub(const E& a, const E& b) const { return NTL::SubMod(a, b, q_); }
  E neg(const E& a) const { return NTL::NegateMod(a, q_); }
  E mul(const E& a, const E& b) const { return NTL::MulMod(a, b, q_); }
  E inv(const E& a) const { return NTL::InvMod(a, q_); }
  bool is_zero(const E& a) const { return NTL::IsZero(a); }
  E from_int(std::int64_t c) const {
    BigInt r(c);
    r %= q_;
    return r;
  }
  E from_big(const BigInt& v) const { return v % q_; }
  BigInt to_big(const E& a) const { return a; }
  E random(Rng& rng) const { return random_below(rng, q_); }
  E row_dot(const std::uint32_t* cols, const std::int32_t* coefs, std::size_t n,
            const std::vector<E>& x) const {
    BigInt acc(0);
    BigInt t;
    for (std::size_t k = 0; k < n; ++k) {
      NTL::mul(t, x[cols[k]], static_cast<long>(coefs[k]));
      acc += t;
    }
    acc %= q_;
    return acc;
  }

 private:
  BigInt q_;
};

// Compressed sparse rows.
struct Csr {
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  std::vector<std::uint64_t> start{0};
  std::vector<std::uint32_t> col;
  std::vector<std::int32_t> coef;

  Csr transpose() const {
    Csr t;
    t.rows = cols;
    t.cols = rows;
    std::vector<std::uint64_t> count(cols + 1, 0);
    for (const std::uint32_t c : col) ++count[c + 1];
    for (std::uint32_t c = 0; c < cols; ++c) count[c + 1] += count[c];
    t.start = count;
    t.col.resize(col.size());
    t.coef.resize(coef.size());
    std::vector<std::uint64_t> pos(count.begin(), count.end() - 1);
    for (std::uint32_t r = 0; r < rows; ++r) {
      for (std::uint64_t k = start[r]; k < start[r + 1]; ++k) {
        const std::uint64_t at = pos[col[k]]++;
        t.col[at] = r;
        t.coef[at] = coef[k];
      }
    }
    return t;
  }
};

// Runs body(begin, end) over [0, n) split in `threads` contiguous ranges. Each
// index is computed by one thread only, so results never depend on the split.
template <class Body>
void parallel_ranges(std::uint32_t n, int threads, const Body& body) {
  if (threads <= 1 || n < 64) {
    body(0U, n);
    return;
  }
  const std::uint32_t step =
      (n + static_cast<std::uint32_t>(threads) - 1) / static_cast<std::uint32_t>(threads);
  parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t t, int) {
    const std::uint32_t lo = std::min(n, step * static_cast<std::uint32_t>(t));
    const std::uint32_t hi = std::min(n, lo + step);
    if (lo < hi) body(lo, hi);
  });
}

template <class F>
std::vector<typename F::E> multiply(const F& f, const Csr& a, const std::vector<typename F::E>& x,
                                    std::uint64_t& ops, int threads) {
  std::vector<typename F::E> y(a.rows);
  parallel_ranges(a.rows, threads, [&](std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t r = lo; r < hi; ++r) {
      const std::uint64_t s = a.start[r];
      y[r] = f.row_dot(&a.col[s], &a.coef[s], a.start[r + 1] - s, x);
    }
  });
  ops += a.col.size() + 4 * static_cast<std::uint64_t>(a.rows);
  return y;
}

// Dense Gaussian elimination: a solution of A·x = b (A given as CSR, M × n), with
// free variables left empty. Forward elimination (rows below the pivot only, in
// parallel), then back-substitution.
template <class F>
std::vector<std::optional<typename F::E>> dense_solve(const F& f, const Csr& a,
                                                      const std::vector<typename F::E>& b,
                                                      std::uint64_t& ops, int threads,
                                                      const std::function<void(double)>& progress) {
  using E = typename F::E;
  const std::uint32_t m = a.rows;
  const std::uint32_t n = a.cols;
  std::vector<std::vector<E>> rows(m, std::vector<E>(n + 1, f.zero()));
  for (std::uint32_t r = 0; r < m; ++r) {
    for (std::uint64_t k = a.start[r]; k < a.start[r + 1]; ++k) {
      rows[r][a.col[k]] = f.from_int(a.coef[k]);
    }
    rows[r][n] = b[r];
  }
  std::vector<std::int64_t> pivot_row_of(n, -1);
  std::uint32_t next = 0;
  for (std::uint32_t c = 0; c < n && next < m; ++c) {
    std::uint32_t piv = next;
    while (piv < m && f.is_zero(rows[piv][c])) ++piv;
    if (piv == m) continue;
    std::swap(rows[piv], rows[next]);
    const E inv = f.inv(rows[next][c]);
    for (std::uint32_t k = c; k <= n; ++k) rows[next][k] = f.mul(rows[next][k], inv);
    const std::vector<E>& prow = rows[next];
    // Nonzero positions of the pivot row, so sparse leftovers cost less.
    std::vector<std::uint32_t> nz;
    for (std::uint32_t k = c + 1; k <= n; ++k) {
      if (!f.is_zero(prow[k])) nz.push_back(k);
    }
    const std::uint32_t below = m - next - 1;
    parallel_ranges(below, threads, [&](std::uint32_t lo, std::uint32_t hi) {
      for (std::uint32_t i = lo; i < hi; ++i) {
        std::vector<E>& row = rows[next + 1 + i];
        if (f.is_zero(row[c])) continue;
        const E factor = row[c];
        row[c] = f.zero();
        for (const std::uint32_t k : nz) row[k] = f.sub(row[k], f.mul(factor, prow[k]));
      }
    });
    ops += static_cast<std::uint64_t>(below) * nz.size();
    pivot_row_of[c] = next;
    ++next;
    if (progress && c % 64 == 0) progress(static_cast<double>(c) / n);
  }
  // Rows below the rank must be 0 = 0, else the system is inconsistent.
  for (std::uint32_t r = next; r < m; ++r) {
    if (!f.is_zero(rows[r][n])) throw std::runtime_error("inconsistent relations");
  }
  // Back-substitution, last pivot first; a pivot whose row needs a free column (or
  // an undetermined one) is left undetermined.
  std::vector<std::optional<E>> x(n);
  for (std::uint32_t c = n; c-- > 0;) {
    if (pivot_row_of[c] < 0) continue;
    const auto& row = rows[pivot_row_of[c]];
    E value = row[n];
    bool known = true;
    for (std::uint32_t k = c + 1; k < n && known; ++k) {
      if (f.is_zero(row[k])) continue;
      if (!x[k]) {
        known = false;
      } else {
        value = f.sub(value, f.mul(row[k], *x[k]));
      }
    }
    ops += n - c;
    if (known) x[c] = value;
  }
  return x;
}

// Wiedemann: for a square nonsingular B the minimal polynomial f of the sequence
// u·Bⁱ·r gives x = −f(0)⁻¹ Σ f_i B^{i−1} r with B·x = r. First B = the first n rows
// of A (one product a step; fails when those rows are singular), then the
// symmetric B = AᵀA with r = Aᵀb (two products a step, nonsingular whenever A
// has full column rank, up to probability ~n/q). Every candidate is checked
// against all of A·x = b; new projections on failure.
template <class F>
std::optional<std::vector<typename F::E>> wiedemann_solve(
    const F& f, const Csr& a, const std::vector<typename F::E>& b, const BigInt& q,
    std::uint64_t seed, std::uint64_t& ops, int threads,
    const std::function<void(double)>& progress) {
  using E = typename F::E;
  const std::uint32_t n = a.cols;
  Csr square = a;
  square.rows = n;
  square.start.resize(n + 1);
  square.col.resize(square.start[n]);
  square.coef.resize(square.start[n]);
  Csr at;
  std::vector<E> rhs;
  bool symmetric = false;
  auto apply_b = [&](const std::vector<E>& v) {
    if (!symmetric) return multiply(f, square, v, ops, threads);
    return multiply(f, at, multiply(f, a, v, ops, threads), ops, threads);
  };
  Rng rng(seed);
  NTL::ZZ_pPush push(q);
  for (int attempt = 0; attempt < 5; ++attempt) {
    if (attempt == 0) rhs.assign(b.begin(), b.begin() + n);
    if (attempt == 2) {
      symmetric = true;
      at = a.transpose();
      rhs = multiply(f, at, b, ops, threads);
    }
    // A projection on 16 random coordinates with random weights: cheap per step
    // and as good as a dense one with probability about 1 − n/q.
    std::vector<std::pair<std::uint32_t, E>> u;
    for (int k = 0; k < 16; ++k)
      u.emplace_back(static_cast<std::uint32_t>(uniform_below(rng, n)), f.random(rng));
    const long terms = 2 * static_cast<long>(n) + 2;
    NTL::vec_ZZ_p seq;
    seq.SetLength(terms);
    std::vector<E> v = rhs;
    for (long i = 0; i < terms; ++i) {
      E s = f.zero();
      for (const auto& [coord, w] : u) s = f.add(s, f.mul(w, v[coord]));
      NTL::conv(seq[i], f.to_big(s));
      // About 3n products per attempt: 2n for the sequence, n for the solution.
      if (progress && i % 64 == 0) progress(std::min(0.99, static_cast<double>(i) / (1.5 * terms)));
      if (i + 1 < terms) v = apply_b(v);
    }
    NTL::ZZ_pX minpoly;
    NTL::MinPolySeq(minpoly, seq, static_cast<long>(n) + 1);
    ops += static_cast<std::uint64_t>(terms) * 64;  // half-gcd: a few multiplications per term
    const long degree = NTL::deg(minpoly);
    if (degree < 1 || NTL::IsZero(NTL::coeff(minpoly, 0))) continue;
    // Horner: acc = f_d·r, acc = B·acc + f_i·r for i = d−1 … 1.
    std::vector<E> coeffs(degree + 1);
    for (long i = 0; i <= degree; ++i) coeffs[i] = f.from_big(NTL::rep(NTL::coeff(minpoly, i)));
    std::vector<E> acc(n);
    for (std::uint32_t k = 0; k < n; ++k) acc[k] = f.mul(coeffs[degree], rhs[k]);
    for (long i = degree - 1; i >= 1; --i) {
      acc = apply_b(acc);
      for (std::uint32_t k = 0; k < n; ++k) acc[k] = f.add(acc[k], f.mul(coeffs[i], rhs[k]));
      ops += n;
      if (progress && i % 64 == 0) {
        progress(std::min(0.99, (terms + static_cast<double>(degree - i)) / (1.5 * terms)));
      }
    }
    const E scale = f.neg(f.inv(coeffs[0]));
    for (std::uint32_t k = 0; k < n; ++k) acc[k] = f.mul(acc[k], scale);
    const std::vector<E> check = multiply(f, a, acc, ops, threads);
    bool ok = true;
    for (std::uint32_t r = 0; r < a.rows && ok; ++r) ok = check[r] == b[r];
    if (ok) return acc;
  }
  return std::nullopt;
}

// Structured Gaussian elimination state.
class Eliminator {
 public:
  Eliminator(const std::vector<SparseRow>& rows, std::uint32_t columns, std::uint32_t reference)
      : rows_(rows),
        active_(rows.size(), true),
        weight_(columns, 0),
        col_rows_(columns),
        dead_(columns, false),
        eliminated_(columns, false),
        reference_(reference) {
    for (std::uint32_t r = 0; r < rows_.size(); ++r) {
      for (const auto& [c, e] : rows_[r]) {
        ++weight_[c];
        col_rows_[c].push_back(r);
      }
      nonzeros_ += rows_[r].size();
    }
    active_rows_ = rows_.size();
    for (std::uint32_t c = 0; c < columns; ++c) active_cols_ += weight_[c] > 0;
  }

  void prune_singletons() {
    std::vector<std::uint32_t> queue;
    for (std::uint32_t c = 0; c < weight_.size(); ++c) {
      if (weight_[c] == 1) queue.push_back(c);
    }
    while (!queue.empty()) {
      const std::uint32_t c = queue.back();
      queue.pop_back();
      if (weight_[c] != 1) continue;
      for (const std::uint32_t r : col_rows_[c]) {
        if (active_[r] && contains(r, c)) {
          remove_row(r, &queue);
          break;
        }
      }
    }
    for (std::uint32_t c = 0; c < weight_.size(); ++c) {
      if (weight_[c] == 0 && !eliminated_[c]) dead_[c] = true;
    }
  }

  // Drops the heaviest rows until the excess (rows − columns) is `keep`.
  void trim_excess(std::uint64_t keep) {
    for (int round = 0; round < 8 && active_rows_ > active_cols_ + keep; ++round) {
      std::vector<std::pair<std::size_t, std::uint32_t>> by_weight;
      for (std::uint32_t r = 0; r < rows_.size(); ++r) {
        if (active_[r]) by_weight.emplace_back(rows_[r].size(), r);
      }
      std::sort(by_weight.begin(), by_weight.end(), std::greater<>());
      const std::uint64_t drop = active_rows_ - active_cols_ - keep;
      for (std::uint64_t k = 0; k < drop && k < by_weight.size(); ++k)
        remove_row(by_weight[k].second, nullptr);
      prune_singletons();
    }
  }

  // Merges columns of weight ≤ max_weight through a ±1 pivot, lightest first,
  // while the rows stay below max_row_weight on average.
  void merge(std::uint32_t max_weight, double max_average_row_weight, std::uint64_t& ops) {
    using Item = std::pair<std::uint32_t, std::uint32_t>;  // (weight, column)
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (std::uint32_t c = 0; c < weight_.size(); ++c) {
      if (weight_[c] >= 1 && c != reference_) heap.emplace(weight_[c], c);
    }
    std::vector<bool> skipped(weight_.size(), false);
    while (!heap.empty()) {
      const auto [w, c] = heap.top();
      heap.pop();
      if (eliminated_[c] || dead_[c] || skipped[c] || weight_[c] == 0) continue;
      if (weight_[c] != w) {
        heap.emplace(weight_[c], c);
        continue;
      }
      if (w > max_weight) break;
      if (static_cast<double>(nonzeros_) >
          max_average_row_weight * static_cast<double>(active_rows_))
        break;
      // The pivot: the lightest active row with coefficient ±1 in column c.
      std::vector<std::uint32_t> holders;
      std::int64_t pivot = -1;
      ++stamp_now_;
      std::vector<std::uint32_t> fresh;
      for (const std::uint32_t r : col_rows_[c]) {
        if (!active_[r] || stamp_[r] == stamp_now_ || !contains(r, c)) continue;
        stamp_[r] = stamp_now_;
        fresh.push_back(r);
        holders.push_back(r);
        const std::int32_t e = coefficient(r, c);
        if ((e == 1 || e == -1) && (pivot < 0 || rows_[r].size() < rows_[pivot].size())) pivot = r;
      }
      col_rows_[c] = fresh;  // drop stale entries
      if (pivot < 0) {
        skipped[c] = true;
        continue;
      }
      const SparseRow& prow = rows_[pivot];
      const std::int32_t ep = coefficient(static_cast<std::uint32_t>(pivot), c);
      std::vector<std::pair<std::uint32_t, SparseRow>> updated;
      bool too_big = false;
      for (const std::uint32_t r : holders) {
        if (r == pivot) continue;
        const std::int64_t factor = static_cast<std::int64_t>(coefficient(r, c)) * ep;
        SparseRow merged;
        merged.reserve(rows_[r].size() + prow.size());
        auto a = rows_[r].begin();
        auto b = prow.begin();
        while (a != rows_[r].end() || b != prow.end()) {
          std::int64_t value;
          std::uint32_t col;
          if (b == prow.end() || (a != rows_[r].end() && a->first < b->first)) {
            col = a->first;
            value = a->second;
            ++a;
          } else if (a == rows_[r].end() || b->first < a->first) {
            col = b->first;
            value = -factor * b->second;
            ++b;
          } else {
            col = a->first;
            value = a->second - factor * b->second;
            ++a;
            ++b;
          }
          if (value == 0) continue;
          if (value > (1 << 23) || value < -(1 << 23)) too_big = true;
          merged.emplace_back(col, static_cast<std::int32_t>(value));
        }
        ops += merged.size();
        updated.emplace_back(r, std::move(merged));
      }
      if (too_big) {
        skipped[c] = true;
        continue;
      }
      for (auto& [r, merged] : updated) replace_row(r, std::move(merged));
      steps_.emplace_back(c, prow);
      remove_row(static_cast<std::uint32_t>(pivot), nullptr);
      eliminated_[c] = true;
    }
  }

  std::uint64_t active_rows() const { return active_rows_; }
  std::uint64_t active_columns() const { return active_cols_; }
  std::uint64_t nonzeros() const { return nonzeros_; }

  // The remaining system: active rows over active columns, the reference moved to
  // the right side. Column map: compact index → original column.
  void reduced(Csr& a, std::vector<std::int64_t>& rhs_coef,
               std::vector<std::uint32_t>& col_of) const {
    std::vector<std::int64_t> index(weight_.size(), -1);
    col_of.clear();
    for (std::uint32_t c = 0; c < weight_.size(); ++c) {
      if (weight_[c] > 0 && c != reference_) {
        index[c] = static_cast<std::int64_t>(col_of.size());
        col_of.push_back(c);
      }
    }
    a = Csr{};
    a.cols = static_cast<std::uint32_t>(col_of.size());
    rhs_coef.clear();
    for (std::uint32_t r = 0; r < rows_.size(); ++r) {
      if (!active_[r]) continue;
      std::int64_t ref = 0;
      for (const auto& [c, e] : rows_[r]) {
        if (c == reference_) {
          ref = e;
        } else {
          a.col.push_back(static_cast<std::uint32_t>(index[c]));
          a.coef.push_back(e);
        }
      }
      a.start.push_back(a.col.size());
      rhs_coef.push_back(-ref);
      ++a.rows;
    }
  }

  // Back-substitution of merged columns, last merge first.
  template <class F>
  void back_substitute(const F& f, std::vector<std::optional<typename F::E>>& x) const {
    for (auto it = steps_.rbegin(); it != steps_.rend(); ++it) {
      const auto& [c, row] = *it;
      typename F::E sum = f.zero();
      std::int32_t ec = 0;
      bool known = true;
      for (const auto& [col, e] : row) {
        if (col == c) {
          ec = e;
          continue;
        }
        if (!x[col]) {
          known = false;
          break;
        }
        sum = f.add(sum, f.mul(f.from_int(e), *x[col]));
      }
      // ec·x_c + sum = 0 with ec = ±1.
      if (known) x[c] = ec == 1 ? f.neg(sum) : sum;
    }
  }

 private:
  bool contains(std::uint32_t r, std::uint32_t c) const {
    const auto& row = rows_[r];
    auto it = std::lower_bound(row.begin(), row.end(), std::make_pair(c, std::int32_t{-(1 << 30)}));
    return it != row.end() && it->first == c;
  }
  std::int32_t coefficient(std::uint32_t r, std::uint32_t c) const {
    const auto& row = rows_[r];
    auto it = std::lower_bound(row.begin(), row.end(), std::make_pair(c, std::int32_t{-(1 << 30)}));
    return it != row.end() && it->first == c ? it->second : 0;
  }
  void remove_row(std::uint32_t r, std::vector<std::uint32_t>* queue) {
    if (!active_[r]) return;
    active_[r] = false;
    --active_rows_;
    nonzeros_ -= rows_[r].size();
    for (const auto& [c, e] : rows_[r]) {
      if (--weight_[c] == 0) --active_cols_;
      if (queue && weight_[c] == 1) queue->push_back(c);
    }
  }
  void replace_row(std::uint32_t r, SparseRow merged) {
    nonzeros_ = nonzeros_ - rows_[r].size() + merged.size();
    for (const auto& [c, e] : rows_[r]) {
      if (--weight_[c] == 0) --active_cols_;
    }
    for (const auto& [c, e] : merged) {
      if (weight_[c]++ == 0) ++active_cols_;
      col_rows_[c].push_back(r);
    }
    rows_[r] = std::move(merged);
  }

  std::vector<SparseRow> rows_;
  std::vector<bool> active_;
  std::vector<std::uint32_t> weight_;
  std::vector<std::vector<std::uint32_t>> col_rows_;
  std::vector<bool> dead_;
  std::vector<bool> eliminated_;
  std::uint32_t reference_;
  std::uint64_t active_rows_ = 0;
  std::uint64_t active_cols_ = 0;
  std::uint64_t nonzeros_ = 0;
  std::vector<std::pair<std::uint32_t, SparseRow>> steps_;
  std::vector<std::uint32_t> stamp_ = std::vector<std::uint32_t>(rows_.size(), 0);
  std::uint32_t stamp_now_ = 0;
};

constexpr double merge_density = 60.0;            // average row weight to stop merging at
constexpr std::uint64_t dense_after_merge = 800;  // at most this many columns: merge fully
constexpr std::uint32_t dense_limit = 1000;       // columns; above, Wiedemann

template <class F>
std::vector<std::optional<BigInt>> solve_with(const F& f, Eliminator& elim, std::uint32_t columns,
                                              std::uint32_t reference, const BigInt& q,
                                              std::uint64_t seed, int threads,
                                              LinearAlgebraStats& stats,
                                              const std::function<void(double)>& progress) {
  using E = typename F::E;
  Csr a;
  std::vector<std::int64_t> rhs_coef;
  std::vector<std::uint32_t> col_of;
  elim.reduced(a, rhs_coef, col_of);
  stats.reduced_columns = a.cols;
  stats.reduced_nonzeros = a.col.size();
  std::vector<E> b(a.rows);
  for (std::uint32_t r = 0; r < a.rows; ++r) b[r] = f.from_int(rhs_coef[r]);
  std::vector<std::optional<E>> x(columns);
  x[reference] = f.one();
  if (a.cols <= dense_limit) {
    stats.wiedemann = false;
    const auto sol = dense_solve(f, a, b, stats.field_operations, threads, progress);
    for (std::uint32_t k = 0; k < a.cols; ++k) x[col_of[k]] = sol[k];
  } else {
    stats.wiedemann = true;
    const auto sol = wiedemann_solve(f, a, b, q, seed, stats.field_operations, threads, progress);
    if (!sol) throw std::runtime_error("Wiedemann found no solution");
    for (std::uint32_t k = 0; k < a.cols; ++k) x[col_of[k]] = (*sol)[k];
  }
  elim.back_substitute(f, x);
  std::vector<std::optional<BigInt>> result(columns);
  for (std::uint32_t c = 0; c < columns; ++c) {
    if (x[c]) result[c] = f.to_big(*x[c]);
  }
  return result;
}

}  // namespace

std::pair<std::uint64_t, std::uint64_t> rows_and_columns_after_pruning(
    const std::vector<SparseRow>& rows, std::uint32_t columns) {
  Eliminator elim(rows, columns, 0);
  elim.prune_singletons();
  return {elim.active_rows(), elim.active_columns()};
}

std::vector<std::optional<BigInt>> solve_relations_mod(
    const std::vector<SparseRow>& rows, std::uint32_t columns, std::uint32_t reference,
    const BigInt& q, std::uint64_t seed, int threads, LinearAlgebraStats& stats,
    const std::function<void(double)>& progress) {
  Eliminator elim(rows, columns, reference);
  elim.prune_singletons();
  stats.rows_after_pruning = elim.active_rows();
  stats.columns_after_pruning = elim.active_columns();
  elim.trim_excess(48);
  // Merging to an average row weight of 60 keeps Wiedemann's products cheap; when
  // that leaves few columns, merging on to full density and dense elimination is
  // faster still (measured, dlp/README.md "Linear algebra").
  elim.merge(1000, merge_density, stats.field_operations);
  if (elim.active_columns() <= dense_after_merge) {
    elim.merge(1000, 1000.0, stats.field_operations);
  }
  if (NTL::NumBits(q) <= 64)
    return solve_with(WordField(q), elim, columns, reference, q, seed, threads, stats, progress);
  if (NTL::NumBits(q) <= 127) {
    return solve_with(DoubleWordField(q), elim, columns, reference, q, seed, threads, stats,
                      progress);
  }
  if (NTL::NumBits(q) <= 191) {
    return solve_with(MultiWordField<3>(q), elim, columns, reference, q, seed, threads, stats,
                      progress);
  }
  return solve_with(BigField(q), elim, columns, reference, q, seed, threads, stats, progress);
}

}  // namespace pqrl::dlp::detail
