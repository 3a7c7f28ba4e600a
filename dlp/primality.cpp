#include "pqrl/dlp/primality.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

#include "pqrl/dlp/montgomery.hpp"

namespace pqrl::dlp {

namespace {

constexpr std::array<std::uint64_t, 12> deterministic_bases{2,  3,  5,  7,  11, 13,
                                                            17, 19, 23, 29, 31, 37};

// The 168 primes below 1000, for trial division (a constexpr sieve).
constexpr auto small_primes = [] {
  std::array<bool, 1000> composite{};
  std::array<std::uint16_t, 168> primes{};
  std::size_t count = 0;
  for (std::size_t i = 2; i < composite.size(); ++i) {
    if (composite[i]) continue;
    primes[count++] = static_cast<std::uint16_t>(i);
    for (std::size_t j = i * i; j < composite.size(); j += i) composite[j] = true;
  }
  return primes;
}();

// Strong probable prime to base a (Montgomery form), odd n ≥ 3, n−1 = d·2^s.
bool strong_probable_prime_u64(const detail::Montgomery& mont, std::uint64_t d, int s,
                               std::uint64_t a) {
  const std::uint64_t n = mont.modulus();
  a %= n;
  if (a == 0) return true;  // base ≡ 0: not a witness (only happens for n ≤ 37)
  const std::uint64_t minus_one = mont.to_mont(n - 1);
  std::uint64_t x = mont.pow(mont.to_mont(a), d);
  if (x == mont.one() || x == minus_one) return true;
  for (int r = 1; r < s; ++r) {
    x = mont.mul(x, x);
    if (x == minus_one) return true;
    if (x == mont.one()) return false;
  }
  return false;
}

// Halves v modulo odd n (v in [0, n)).
void half_mod(BigInt& v, const BigInt& n) {
  if (NTL::IsOdd(v)) v += n;
  v >>= 1;
}

}  // namespace

bool is_prime_u64(std::uint64_t n) noexcept {
  if (n < 2) return false;
  for (const std::uint64_t p : deterministic_bases) {
    if (n % p == 0) return n == p;
  }
  if (n < 37 * 37) return true;
  std::uint64_t d = n - 1;
  int s = 0;
  while ((d & 1U) == 0) {
    d >>= 1U;
    ++s;
  }
  const detail::Montgomery mont(n);
  for (const std::uint64_t a : deterministic_bases) {
    if (!strong_probable_prime_u64(mont, d, s, a)) return false;
  }
  return true;
}

bool is_strong_probable_prime(const BigInt& n, const BigInt& base) {
  if (n <= 3 || NTL::IsOdd(n) == 0) {
    throw std::domain_error(
        fmt::format("is_strong_probable_prime: n = {} must be odd and > 3", to_string(n)));
  }
  if (base < 2 || base > n - 2) {
    throw std::domain_error(
        fmt::format("is_strong_probable_prime: base {} outside [2, n-2] for n = {}",
                    to_string(base), to_string(n)));
  }
  const BigInt n_minus_1 = n - 1;
  BigInt d = n_minus_1;
  const long s = NTL::MakeOdd(d);  // n − 1 = d·2^s
  BigInt x = NTL::PowerMod(base, d, n);
  if (x == 1 || x == n_minus_1) return true;
  for (long r = 1; r < s; ++r) {
    NTL::SqrMod(x, x, n);
    if (x == n_minus_1) return true;
    if (x == 1) return false;
  }
  return false;
}

bool is_strong_lucas_probable_prime(const BigInt& n) {
  if (n <= 2 || NTL::IsOdd(n) == 0) {
    throw std::domain_error(
        fmt::format("is_strong_lucas_probable_prime: n = {} must be odd and > 2", to_string(n)));
  }
  // A perfect square has Jacobi(D/n) ≠ −1 for every D, so Selfridge's search would not end.
  const BigInt root = NTL::SqrRoot(n);
  if (root * root == n) return false;
  // Selfridge's method A: D = 5, −7, 9, −11, ...
  long d_abs = 5;
  long sign = 1;
  BigInt D;
  while (true) {
    D = d_abs * sign;
    BigInt d_mod = D % n;  // NTL's % gives a result in [0, n)
    const long j = NTL::Jacobi(d_mod, n);
    if (j == -1) break;
    // j == 0 with |D| < n means a proper factor gcd(D, n).
    if (j == 0 && n > d_abs) return false;
    d_abs += 2;
    sign = -sign;
  }
  // P = 1, Q = (1 − D)/4.
  const BigInt Q = (BigInt(1) - D) / 4;
  BigInt q_mod = Q % n;
  BigInt d_mod = D % n;
  // n + 1 = d·2^s with d odd.
  BigInt m = n + 1;
  long s = 0;
  while (!NTL::IsOdd(m)) {
    m >>= 1;
    ++s;
  }
  // Left-to-right binary ladder over the bits of d for (U_k, V_k, Q^k), P = 1:
  //   U_2k = U_k V_k, V_2k = V_k^2 − 2Q^k, U_{k+1} = (U_k + V_k)/2, V_{k+1} = (D U_k + V_k)/2.
  BigInt u(1), v(1), qk = q_mod;  // k = 1: U_1 = 1, V_1 = P = 1, Q^1
  BigInt t;
  for (long bit = NTL::NumBits(m) - 2; bit >= 0; --bit) {
    NTL::MulMod(u, u, v, n);
    NTL::SqrMod(v, v, n);
    NTL::SubMod(v, v, NTL::AddMod(qk, qk, n), n);
    NTL::SqrMod(qk, qk, n);
    if (NTL::bit(m, bit)) {
      BigInt u_next = u + v;
      if (u_next >= n) u_next -= n;
      half_mod(u_next, n);
      NTL::MulMod(t, d_mod, u, n);
      BigInt v_next = t + v;
      if (v_next >= n) v_next -= n;
      half_mod(v_next, n);
      u = u_next;
      v = v_next;
      NTL::MulMod(qk, qk, q_mod, n);
    }
  }
  if (NTL::IsZero(u) || NTL::IsZero(v)) return true;
  for (long r = 1; r < s; ++r) {
    // V_2k = V_k^2 − 2Q^k
    NTL::SqrMod(v, v, n);
    NTL::SubMod(v, v, NTL::AddMod(qk, qk, n), n);
    if (NTL::IsZero(v)) return true;
    NTL::SqrMod(qk, qk, n);
  }
  return false;
}

bool is_prime(const BigInt& n) {
  if (n < 2) return false;
  if (NTL::NumBits(n) <= 64) return is_prime_u64(to_u64(n));
  for (const std::uint16_t p : small_primes) {
    if (NTL::rem(n, static_cast<long>(p)) == 0)
      return false;  // n > 2^64 > p, so divisible means composite
  }
  return is_strong_probable_prime(n, BigInt(2)) && is_strong_lucas_probable_prime(n);
}

}  // namespace pqrl::dlp
