#include "pqrl/learners/svm/binomial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pqrl::learners::svm {

namespace {

// L(y) = log1p(y) - y + y²/2 - y³/3 = Σ_{j≥4} (-1)^{j+1} y^j / j, without cancellation.
double log1p_remainder(double y) {
  if (std::fabs(y) < 0.05) {
    double term = y * y * y * y;  // y^4
    double sum = 0.0;
    double sign = -1.0;
    for (int j = 4; j < 40; ++j) {
      const double add = sign * term / j;
      sum += add;
      if (std::fabs(add) <= 1e-18 * std::fabs(sum)) break;
      term *= y;
      sign = -sign;
    }
    return sum;
  }
  return std::log1p(y) - y + y * y / 2.0 - y * y * y / 3.0;
}

// Loader's stirlerr(n) = log(n!) - log(sqrt(2πn) (n/e)^n).
long double stirlerr(long double n) {
  constexpr long double s0 = 1.0L / 12.0L, s1 = 1.0L / 360.0L, s2 = 1.0L / 1260.0L,
                        s3 = 1.0L / 1680.0L, s4 = 1.0L / 1188.0L;
  if (n <= 15.0L) {
    return std::lgamma(n + 1.0L) - (n + 0.5L) * std::log(n) + n -
           0.5L * std::log(2.0L * 3.14159265358979323846264338327950288L);
  }
  const long double nn = n * n;
  if (n > 500) return (s0 - s1 / nn) / n;
  if (n > 80) return (s0 - (s1 - s2 / nn) / nn) / n;
  if (n > 35) return (s0 - (s1 - (s2 - s3 / nn) / nn) / nn) / n;
  return (s0 - (s1 - (s2 - (s3 - s4 / nn) / nn) / nn) / nn) / n;
}

// Loader's bd0(x, m) = x log(x/m) + m - x, stable when x ≈ m.
long double bd0(long double x, long double m) {
  if (std::fabs(x - m) < 0.1L * (x + m)) {
    long double v = (x - m) / (x + m);
    long double s = (x - m) * v;
    long double ej = 2.0L * x * v;
    v = v * v;
    for (int j = 1; j < 1000; ++j) {
      ej *= v;
      const long double s1 = s + ej / (2 * j + 1);
      if (s1 == s) return s1;
      s = s1;
    }
    return s;
  }
  return x * std::log(x / m) + m - x;
}

}  // namespace

double sample_gamma(Rng& rng, double a) {
  const double d = a - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    const double x = standard_normal(rng);
    const double y = c * x;
    if (y <= -1.0) continue;
    const double u = uniform01(rng);
    // Marsaglia–Tsang accepts iff log u < x²/2 + d(1 - v + log v), v = (1+y)³.
    // Expanding, the x²/2 cancels exactly against d's quadratic term, leaving
    // 3d·L(y); written this way it has no cancellation for large d.
    if (u > 0.0 && std::log(u) < 3.0 * d * log1p_remainder(y)) {
      const double one_plus = 1.0 + y;
      return d * one_plus * one_plus * one_plus;
    }
  }
}

double sample_beta(Rng& rng, double a, double b) {
  const double ga = sample_gamma(rng, a);
  const double gb = sample_gamma(rng, b);
  return ga / (ga + gb);
}

std::uint64_t sample_binomial(Rng& rng, std::uint64_t trials, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(fmt::format("sample_binomial: probability {} outside [0, 1]", q));
  }
  std::uint64_t count = 0;
  std::uint64_t n = trials;
  double p = q;
  while (n > 64 && p > 0.0 && p < 1.0) {
    const std::uint64_t i = n / 2 + 1;  // order statistic of n uniforms
    const double x = sample_beta(rng, static_cast<double>(i), static_cast<double>(n + 1 - i));
    if (p < x) {
      // The successes are the uniforms below p, all among the i-1 below x.
      n = i - 1;
      p = p / x;
    } else {
      // The i smallest are below x ≤ p; the n-i others are uniform on (x, 1).
      count += i;
      n -= i;
      p = (p - x) / (1.0 - x);
    }
  }
  if (p <= 0.0) return count;
  if (p >= 1.0) return count + n;
  for (std::uint64_t j = 0; j < n; ++j) count += bernoulli(rng, p) ? 1 : 0;
  return count;
}

long double binomial_log_pmf(std::uint64_t j, std::uint64_t trials, long double q) {
  const long double n = static_cast<long double>(trials);
  const long double x = static_cast<long double>(j);
  if (j == 0) return n * std::log1p(-q);
  if (j == trials) return n * std::log(q);
  const long double lc =
      stirlerr(n) - stirlerr(x) - stirlerr(n - x) - bd0(x, n * q) - bd0(n - x, n * (1.0L - q));
  const long double lf =
      std::log(2.0L * 3.14159265358979323846264338327950288L) + std::log(x) + std::log1p(-x / n);
  return lc - 0.5L * lf;
}

std::optional<double> binomial_upper_tail(std::uint64_t trials, double q, std::uint64_t m,
                                          std::uint64_t max_terms) {
  if (m == 0) return 1.0;
  if (m > trials) return 0.0;
  if (q <= 0.0) return 0.0;
  if (q >= 1.0) return 1.0;
  const long double lq = q;
  const long double odds = lq / (1.0L - lq);
  const long double mean = static_cast<long double>(trials) * lq;
  constexpr long double negligible = -760.0L;  // e^-760 < the smallest subnormal double
  // Terms needed before they fall below 1e-21 of the sum: about 10σ near the mean,
  // about 50σ²/|m − mean| further out. Give up at once if that exceeds max_terms.
  const long double sd = std::sqrt(mean * (1.0L - lq));
  const long double gap = std::fabs(static_cast<long double>(m) - mean);
  const long double needed = std::min(10.0L * sd, 50.0L * sd * sd / std::max(gap, 1.0L));
  const bool too_long = needed > static_cast<long double>(max_terms);
  if (static_cast<long double>(m) >= mean) {
    // Upper tail Σ_{j ≥ m}: terms decrease geometrically from j = m.
    const long double log_first = binomial_log_pmf(m, trials, lq);
    const long double ratio =
        static_cast<long double>(trials - m) / static_cast<long double>(m + 1) * odds;
    if (ratio < 1.0L && log_first - std::log1p(-ratio) < negligible) return 0.0;
    if (too_long) return std::nullopt;
    long double term = 1.0L, sum = 1.0L;
    std::uint64_t terms = 0;
    for (std::uint64_t j = m; j < trials; ++j) {
      term *= static_cast<long double>(trials - j) / static_cast<long double>(j + 1) * odds;
      sum += term;
      if (term < 1e-21L * sum) break;
      if (++terms > max_terms) return std::nullopt;
    }
    const long double tail = std::exp(log_first) * sum;
    return static_cast<double>(tail > 1.0L ? 1.0L : tail);
  }
  // Lower tail Σ_{j ≤ m-1}, summed down from j = m-1; the answer is 1 minus it.
  const std::uint64_t top = m - 1;
  const long double log_first = binomial_log_pmf(top, trials, lq);
  const long double ratio =
      static_cast<long double>(top) / static_cast<long double>(trials - top + 1) / odds;
  if (ratio < 1.0L && log_first - std::log1p(-ratio) < negligible) return 1.0;
  if (too_long) return std::nullopt;
  long double term = 1.0L, sum = 1.0L;
  std::uint64_t terms = 0;
  for (std::uint64_t j = top; j > 0; --j) {
    term *= static_cast<long double>(j) / static_cast<long double>(trials - j + 1) / odds;
    sum += term;
    if (term < 1e-21L * sum) break;
    if (++terms > max_terms) return std::nullopt;
  }
  const long double lower = std::exp(log_first) * sum;
  return static_cast<double>(lower > 1.0L ? 0.0L : 1.0L - lower);
}

}  // namespace pqrl::learners::svm
