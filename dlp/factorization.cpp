#include "pqrl/dlp/factorization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "pqrl/dlp/montgomery.hpp"
#include "pqrl/dlp/primality.hpp"

namespace pqrl::dlp {

namespace {

std::uint64_t gcd_u64(std::uint64_t a, std::uint64_t b) noexcept {
  while (b != 0) {
    const std::uint64_t t = a % b;
    a = b;
    b = t;
  }
  return a;
}

// Pollard–Brent rho on odd composite n < 2^64 with polynomial x^2 + c (Montgomery
// form). Products of 128 differences are accumulated before each gcd. Returns a
// non-trivial factor or nullopt when this c fails; `iterations` counts the work.
std::optional<std::uint64_t> brent_u64(std::uint64_t n, std::uint64_t c, std::uint64_t& iterations,
                                       std::uint64_t max_iterations) {
  const detail::Montgomery mont(n);
  const std::uint64_t cm = mont.to_mont(c);
  auto f = [&](std::uint64_t x) {
    std::uint64_t y = mont.mul(x, x) + cm;  // both < n < 2^64: reduce once, watching overflow
    if (y < cm || y >= n) y -= n;
    return y;
  };
  auto abs_diff = [](std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; };
  constexpr std::uint64_t batch = 128;
  std::uint64_t y = mont.to_mont(2);
  std::uint64_t x = y;
  std::uint64_t ys = y;
  std::uint64_t q = mont.one();
  std::uint64_t g = 1;
  for (std::uint64_t r = 1; g == 1; r *= 2) {
    x = y;
    for (std::uint64_t i = 0; i < r; ++i) y = f(y);
    for (std::uint64_t k = 0; k < r && g == 1; k += batch) {
      ys = y;
      const std::uint64_t steps = std::min(batch, r - k);
      for (std::uint64_t i = 0; i < steps; ++i) {
        y = f(y);
        q = mont.mul(q, abs_diff(x, y));
      }
      iterations += steps + (k == 0 ? r : 0);
      g = gcd_u64(q, n);
      if (iterations > max_iterations && g == 1) return std::nullopt;
    }
  }
  if (g == n) {
    // The batch overshot: redo it one step at a time.
    do {
      ys = f(ys);
      g = gcd_u64(abs_diff(x, ys), n);
    } while (g == 1);
  }
  if (g == n) return std::nullopt;
  return g;
}

// The same for big n, on NTL integers.
std::optional<BigInt> brent_big(const BigInt& n, long c, std::uint64_t& iterations,
                                std::uint64_t max_iterations) {
  auto f = [&](BigInt& x) {
    NTL::SqrMod(x, x, n);
    NTL::AddMod(x, x, BigInt(c), n);
  };
  constexpr std::uint64_t batch = 128;
  BigInt y(2), x, ys, q(1), g(1), diff;
  for (std::uint64_t r = 1; g == 1; r *= 2) {
    x = y;
    for (std::uint64_t i = 0; i < r; ++i) f(y);
    for (std::uint64_t k = 0; k < r && g == 1; k += batch) {
      ys = y;
      const std::uint64_t steps = std::min(batch, r - k);
      for (std::uint64_t i = 0; i < steps; ++i) {
        f(y);
        diff = x - y;
        NTL::abs(diff, diff);
        NTL::MulMod(q, q, diff, n);
      }
      iterations += steps + (k == 0 ? r : 0);
      g = NTL::GCD(q, n);
      if (iterations > max_iterations && g == 1) return std::nullopt;
    }
  }
  if (g == n) {
    do {
      f(ys);
      diff = x - ys;
      NTL::abs(diff, diff);
      g = NTL::GCD(diff, n);
    } while (g == 1);
  }
  if (g == n) return std::nullopt;
  return g;
}

// A non-trivial factor of the odd composite n (not a prime power check: rho
// handles prime powers too, since gcd finds the repeated prime).
BigInt split(const BigInt& n, const FactorLimits& limits, const BigInt& original) {
  std::uint64_t iterations = 0;
  const bool small = NTL::NumBits(n) <= 64;
  for (long c = 1; iterations <= limits.rho_iterations_per_cofactor; ++c) {
    if (small) {
      if (auto d = brent_u64(to_u64(n), static_cast<std::uint64_t>(c), iterations,
                             limits.rho_iterations_per_cofactor)) {
        return from_u64(*d);
      }
    } else if (auto d = brent_big(n, c, iterations, limits.rho_iterations_per_cofactor)) {
      return *d;
    }
  }
  throw std::domain_error(
      fmt::format("factor: cannot split the composite cofactor {} of {} within {} "
                  "Pollard-Brent iterations; "
                  "pass the factorization instead",
                  to_string(n), to_string(original), limits.rho_iterations_per_cofactor));
}

void add_factor(std::vector<BigInt>& primes, const BigInt& n, const FactorLimits& limits,
                const BigInt& original) {
  if (n == 1) return;
  if (is_prime(n)) {
    primes.push_back(n);
    return;
  }
  const BigInt d = split(n, limits, original);
  add_factor(primes, d, limits, original);
  add_factor(primes, n / d, limits, original);
}

}  // namespace

Factorization factor(const BigInt& n, const FactorLimits& limits) {
  if (n < 1)
    throw std::domain_error(fmt::format("factor: n = {} must be at least 1", to_string(n)));
  Factorization result;
  BigInt rest = n;
  auto divide_out = [&](std::uint64_t d) {
    long e = 0;
    while (NTL::rem(rest, static_cast<long>(d)) == 0) {
      rest /= static_cast<long>(d);
      ++e;
    }
    if (e > 0) result.push_back({from_u64(d), e});
  };
  divide_out(2);
  divide_out(3);
  const std::uint64_t bound =
      std::min<std::uint64_t>(limits.trial_division_bound, std::uint64_t{1} << 40);
  for (std::uint64_t d = 5; d < bound; d += 6) {
    if (static_cast<std::uint64_t>(NTL::NumBits(rest)) <= 64 && d * d > to_u64(rest)) break;
    divide_out(d);
    if (d + 2 < bound) divide_out(d + 2);
  }
  if (rest == 1) return result;
  std::vector<BigInt> primes;
  add_factor(primes, rest, limits, n);
  std::sort(primes.begin(), primes.end(), [](const BigInt& a, const BigInt& b) { return a < b; });
  for (std::size_t i = 0; i < primes.size();) {
    std::size_t j = i;
    while (j < primes.size() && primes[j] == primes[i]) ++j;
    result.push_back({primes[i], static_cast<long>(j - i)});
    i = j;
  }
  // Trial-division primes are all below the rho primes, so `result` is sorted.
  return result;
}

BigInt product(const Factorization& factorization) {
  BigInt result(1);
  for (const PrimePower& pp : factorization) result *= NTL::power(pp.prime, pp.exponent);
  return result;
}

void check_factorization(const BigInt& n, const Factorization& factorization,
                         const std::string& who) {
  for (std::size_t i = 0; i < factorization.size(); ++i) {
    const PrimePower& pp = factorization[i];
    if (pp.exponent < 1) {
      throw std::domain_error(fmt::format("{}: exponent {} of prime {} must be at least 1", who,
                                          pp.exponent, to_string(pp.prime)));
    }
    if (i > 0 && !(factorization[i - 1].prime < pp.prime)) {
      throw std::domain_error(fmt::format("{}: factorization {} is not sorted by distinct primes",
                                          who, to_string(factorization)));
    }
    if (!is_prime(pp.prime)) {
      throw std::domain_error(fmt::format("{}: factor {} is not prime", who, to_string(pp.prime)));
    }
  }
  const BigInt prod = product(factorization);
  if (prod != n) {
    throw std::domain_error(fmt::format("{}: factorization {} multiplies to {}, not {}", who,
                                        to_string(factorization), to_string(prod), to_string(n)));
  }
}

std::string to_string(const Factorization& factorization) {
  if (factorization.empty()) return "1";
  std::string text;
  for (const PrimePower& pp : factorization) {
    if (!text.empty()) text += " * ";
    text += to_string(pp.prime);
    if (pp.exponent != 1) text += fmt::format("^{}", pp.exponent);
  }
  return text;
}

}  // namespace pqrl::dlp
