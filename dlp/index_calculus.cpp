#include "pqrl/dlp/index_calculus.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/int128.hpp"
#include "pqrl/core/parallel.hpp"
#include "pqrl/dlp/factorization.hpp"
#include "pqrl/dlp/montgomery.hpp"
#include "pqrl/dlp/sieve.hpp"
#include "pqrl/dlp/sparse_linear_algebra.hpp"

namespace pqrl::dlp {

namespace {

using detail::WorkMeter;

// Conversion of index-calculus work into group operations, measured on the
// project VM (dlp/README.md, "Cost unit"): the time of one unit of each kind over
// the time of one multiplication mod p, for p < 2^64 (Montgomery words) and above
// (NTL integers). Rounded up; what matters is that the unit means similar time.
struct Rates {
  double cell;           // a sieve cell (one pass: initialise, add, scan)
  double root;           // one factor-base root of one line
  double survivor;       // trial division of one sieve survivor
  double field_op;       // one operation mod q in the linear algebra
  double trial;          // one descent candidate (half Euclid + trial division), or one
                         // lattice of the lattice descent (Euclid + Gauss reduction)
  double lattice_cell;   // one cell of one side of a descent lattice
  double lattice_prime;  // one sieved prime on one side of a descent lattice (roots,
                         // the Franke–Kleinjung basis and its hits)
};
constexpr Rates word_rates{2.0, 16.0, 1600.0, 8.0, 1200.0, 0.8, 60.0};
constexpr Rates big_rates{0.05, 0.2, 20.0, 0.1, 50.0, 0.025, 1.7};

const Rates& rates_for(const BigInt& p) { return NTL::NumBits(p) <= 64 ? word_rates : big_rates; }

std::uint64_t units(double count, double rate) {
  return static_cast<std::uint64_t>(std::ceil(count * rate));
}

constexpr std::uint32_t chunks_per_wave = 8;
constexpr std::uint64_t max_descent_trials = std::uint64_t{1} << 26;
constexpr std::uint64_t max_descent_lattices = std::uint64_t{1} << 16;
// From this size of p on the descent sieves lattices (measured faster, dlp/README.md).
constexpr long lattice_descent_bits = 40;

__extension__ typedef __int128 sint128;

sint128 to_s128(const BigInt& x) {
  const BigInt m = NTL::abs(x);
  const BigInt hi = m >> 64;
  const uint128 u = (static_cast<uint128>(to_u64(hi)) << 64) | to_u64(m - (hi << 64));
  const auto v = static_cast<sint128>(u);
  return NTL::sign(x) < 0 ? -v : v;
}
constexpr char file_magic[] = "pqrl-index-calculus";
constexpr int file_version = 1;

uint128 to_u128(const BigInt& x) {
  const BigInt hi = x >> 64;
  const BigInt lo = x - (hi << 64);
  return (static_cast<uint128>(to_u64(hi)) << 64) | to_u64(lo);
}

std::string hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// base^e mod p, on words when p < 2^64.
BigInt power_mod(const BigInt& base, const BigInt& e, const BigInt& p) {
  if (NTL::NumBits(p) <= 64 && NTL::IsOdd(p)) {
    const detail::Montgomery m(to_u64(p));
    return from_u64(m.from_mont(m.pow(m.to_mont(to_u64(base % p)), to_u64(e))));
  }
  return NTL::PowerMod(base % p, e, p);
}

// γ^e mod p for many exponents e < 2^bits with one base: a table of
// γ^(d·256^i), so each power costs bits/8 multiplications instead of ~2·bits.
class FixedBasePower {
 public:
  FixedBasePower(const BigInt& gamma, const BigInt& p, long bits) : p_(p) {
    const long windows = (bits + 7) / 8;
    table_.assign(static_cast<std::size_t>(windows), std::vector<BigInt>(256));
    BigInt base = gamma % p;
    for (long i = 0; i < windows; ++i) {
      table_[i][0] = 1;
      for (int d = 1; d < 256; ++d) table_[i][d] = NTL::MulMod(table_[i][d - 1], base, p);
      base = NTL::MulMod(table_[i][255], base, p);  // γ^(256^(i+1))
    }
  }
  BigInt operator()(const BigInt& e) const {
    BigInt result(1);
    const long windows = static_cast<long>(table_.size());
    for (long i = 0; i < windows; ++i) {
      long digit = 0;
      for (int b = 7; b >= 0; --b) digit = 2 * digit + NTL::bit(e, 8 * i + b);
      if (digit != 0) result = NTL::MulMod(result, table_[i][digit], p_);
    }
    return result;
  }
  /// Multiplications per power.
  std::uint64_t cost() const { return table_.size(); }

 private:
  BigInt p_;
  std::vector<std::vector<BigInt>> table_;
};

}  // namespace

IndexCalculusParams default_index_calculus_params(long p_bits) {
  // (bits, B, C, large primes as a multiple of B): measured rule, dlp/README.md.
  struct Row {
    double bits, b, c, lp;
  };
  static constexpr Row rule[] = {{16, 60, 300, 1},           {32, 300, 1200, 1},
                                 {48, 700, 2500, 4},         {64, 1200, 4500, 16},
                                 {80, 2000, 16000, 64},      {96, 6000, 40000, 64},
                                 {112, 10000, 100000, 300},  {128, 15000, 200000, 1000},
                                 {160, 50000, 800000, 1000}, {200, 200000, 4000000, 1000}};
  const double bits = std::clamp(static_cast<double>(p_bits), 16.0, 200.0);
  std::size_t k = 0;
  while (k + 2 < std::size(rule) && rule[k + 1].bits < bits) ++k;
  const Row& lo = rule[k];
  const Row& hi = rule[k + 1];
  const double t = std::clamp((bits - lo.bits) / (hi.bits - lo.bits), 0.0, 1.0);
  auto geo = [t](double a, double b) {
    return std::exp(std::log(a) + t * (std::log(b) - std::log(a)));
  };
  IndexCalculusParams params;
  params.smoothness_bound = static_cast<std::uint32_t>(geo(lo.b, hi.b));
  params.sieve_width = static_cast<std::uint32_t>(geo(lo.c, hi.c));
  params.large_prime_bound =
      static_cast<std::uint64_t>(params.smoothness_bound * geo(lo.lp, hi.lp));
  return params;
}

// The parts of the build and the descent that need the table's private state.
struct IndexCalculusBuilder {
  // Splits v over the table's primes: appends (index, exponent·sign) to `out`.
  // Trial division by the known primes up to `trial_bound` (divisibility by one
  // multiplication with the prime's inverse mod 2^64 or 2^128, and exact division
  // by the same product), then the cofactor must be a known prime or (rarely
  // worth trying) two of them.
  static bool split(const IndexCalculusTable& t, uint128 v, int sign,
                    std::vector<std::pair<std::uint32_t, std::int32_t>>& out,
                    std::uint64_t trial_bound) {
    if (v == 0) return false;
    std::uint32_t i = 0;
    const std::uint32_t trial_end = static_cast<std::uint32_t>(
        std::upper_bound(t.primes_.begin(), t.primes_.begin() + t.divisors_.size(), trial_bound) -
        t.primes_.begin());
    if (!t.primes_.empty() && t.primes_[0] == 2) {
      if ((v & 1) == 0) {
        const auto lo = static_cast<std::uint64_t>(v);
        const int e = lo != 0 ? __builtin_ctzll(lo)
                              : 64 + __builtin_ctzll(static_cast<std::uint64_t>(v >> 64));
        v >>= e;
        out.emplace_back(0, sign * e);
      }
      i = 1;
    }
    for (; i < trial_end && (v >> 64) != 0; ++i) {
      const IndexCalculusTable::Divisor& d = t.divisors_[i];
      uint128 q = v * d.inv128;
      if (q > d.limit128) continue;
      std::int32_t e = 0;
      do {
        v = q;
        ++e;
        q = v * d.inv128;
      } while (q <= d.limit128);
      out.emplace_back(i, sign * e);
    }
    if ((v >> 64) == 0) {
      std::uint64_t w = static_cast<std::uint64_t>(v);
      for (; i < trial_end; ++i) {
        if (w < t.primes_[i]) break;
        const IndexCalculusTable::Divisor& d = t.divisors_[i];
        std::uint64_t q = w * d.inv64;
        if (q > d.limit64) continue;
        std::int32_t e = 0;
        do {
          w = q;
          ++e;
          q = w * d.inv64;
        } while (q <= d.limit64);
        out.emplace_back(i, sign * e);
      }
      v = w;
    }
    if (v == 1) return true;
    auto known = [&](std::uint64_t prime) -> std::optional<std::uint32_t> {
      auto it = t.index_of_.find(prime);
      if (it == t.index_of_.end()) return std::nullopt;
      return it->second;
    };
    if (v <= t.max_prime_) {
      const auto idx = known(static_cast<std::uint64_t>(v));
      if (!idx) return false;
      out.emplace_back(*idx, sign);
      return true;
    }
    // No prime factor up to trial_bound is left (unknown small primes aside), so a
    // cofactor below trial_bound² is a prime above every known one: give up. Only
    // a product of two known primes is worth factoring.
    const uint128 bound = static_cast<uint128>(trial_bound) * trial_bound;
    const uint128 max2 = static_cast<uint128>(t.max_prime_) * t.max_prime_;
    if (v < bound || v > max2) return false;
    BigInt big = from_u64(static_cast<std::uint64_t>(v >> 64));
    big <<= 64;
    big += from_u64(static_cast<std::uint64_t>(v));
    Factorization f;
    try {
      f = factor(big, FactorLimits{1U << 4, 1U << 12});
    } catch (const std::domain_error&) {
      return false;
    }
    for (const PrimePower& pp : f) {
      if (NTL::NumBits(pp.prime) > 64) return false;
      const auto idx = known(to_u64(pp.prime));
      if (!idx) return false;
      out.emplace_back(*idx, sign * static_cast<std::int32_t>(pp.exponent));
    }
    return true;
  }

  // Σ e·log over a split, per part.
  static std::vector<BigInt> sum_logs(
      const IndexCalculusTable& t, const std::vector<std::pair<std::uint32_t, std::int32_t>>& s) {
    std::vector<BigInt> result(t.parts_.size(), BigInt(0));
    for (std::size_t k = 0; k < t.parts_.size(); ++k) {
      for (const auto& [i, e] : s) result[k] += t.logs_[k][i] * e;
      result[k] %= t.parts_[k];
    }
    return result;
  }

  // Finds z = x·g^r ≡ ±a/b (mod p) with a, b splitting over the table; returns r and
  // the logs of z per part. The walk r = r0, r0 + 1, … costs one multiplication a step.
  static std::pair<BigInt, std::vector<BigInt>> descend(const IndexCalculusTable& t,
                                                        const BigInt& x, const BigInt& base,
                                                        std::uint64_t seed, WorkMeter* meter) {
    const BigInt& p = t.p_;
    Rng rng(seed);
    const BigInt order = p - 1;
    BigInt r = random_below(rng, order);
    BigInt z = NTL::MulMod(x % p, NTL::PowerMod(base % p, r, p), p);
    const BigInt root = NTL::SqrRoot(p);
    const Rates& rate = rates_for(p);
    if (meter) meter->spend(4 * static_cast<std::uint64_t>(NTL::NumBits(p)));
    const std::uint64_t trial_bound = std::min<std::uint64_t>(t.params_.smoothness_bound, 4096);
    std::vector<std::pair<std::uint32_t, std::int32_t>> s;
    BigInt r0, r1, t0, t1, quotient, tmp;
    if (NTL::NumBits(p) >= lattice_descent_bits) {
      for (std::uint64_t lattice = 0; lattice < max_descent_lattices; ++lattice) {
        const auto found = sieve_lattice(t, z, meter);
        if (found && !found->empty()) return {r, sum_logs(t, *found)};
        z = NTL::MulMod(z, base % p, p);
        r += 1;
      }
      throw std::runtime_error(
          fmt::format("index calculus: no smooth form of x = {} found in {} lattices (p = {})",
                      to_string(x), max_descent_lattices, to_string(p)));
    }
    for (std::uint64_t trial = 0; trial < max_descent_trials; ++trial) {
      if (meter) meter->spend(units(1, rate.trial));
      // Half extended Euclid on (p, z): r1 ≡ t1·z (mod p) with r1 < √p, |t1| ≲ √p.
      r0 = p;
      r1 = z;
      t0 = 0;
      t1 = 1;
      while (r1 > root) {
        NTL::DivRem(quotient, tmp, r0, r1);
        r0 = r1;
        r1 = tmp;
        tmp = t0 - quotient * t1;
        t0 = t1;
        t1 = tmp;
      }
      s.clear();
      if (!NTL::IsZero(r1) && split(t, to_u128(r1), 1, s, trial_bound) &&
          split(t, to_u128(NTL::abs(t1)), -1, s, trial_bound)) {
        return {r, sum_logs(t, s)};
      }
      z = NTL::MulMod(z, base % p, p);
      r += 1;
    }
    throw std::runtime_error(
        fmt::format("index calculus: no smooth form of x = {} found in {} tries (p = {})",
                    to_string(x), max_descent_trials, to_string(p)));
  }

  // The descent by a lattice sieve (p of lattice_descent_bits or more). For
  // z = x·g^r the pairs (a, b) with a ≡ b·z (mod p) form a lattice of determinant
  // p; its Gauss-reduced basis (u1, v1), (u2, v2) has entries near √p, and
  // (a, b) = i·(u1, v1) + j·(u2, v2) for small (i, j) are all candidates at once,
  // each a little above √p. Both sides are sieved over the known primes ≥ 5 of
  // the factor base, a row j at a time (i·u1 + j·u2 ≡ 0 mod ℓ is one residue
  // class of i per row, moving by a fixed step from row to row), and only the
  // cells where both log sums come within the large-prime bound of the size are
  // trial-divided. One lattice replaces ~10^5 candidates of the walk at the cost
  // of ~10^3 of them. Returns nullopt when the lattice is too skewed to sieve.
  static std::optional<std::vector<std::pair<std::uint32_t, std::int32_t>>> sieve_lattice(
      const IndexCalculusTable& t, const BigInt& z, WorkMeter* meter) {
    const BigInt& p = t.p_;
    const Rates& rate = rates_for(p);
    // Half extended Euclid on (p, z): consecutive (r, t) with r ≡ t·z straddling √p.
    const BigInt root = NTL::SqrRoot(p);
    BigInt r0 = p, r1 = z, t0(0), t1(1), quotient, tmp;
    while (r1 > root) {
      NTL::DivRem(quotient, tmp, r0, r1);
      r0 = r1;
      r1 = tmp;
      tmp = t0 - quotient * t1;
      t0 = t1;
      t1 = tmp;
    }
    // Lagrange–Gauss reduction of (r1, t1), (r0, t0).
    BigInt a1 = r1, b1 = t1, a2 = r0, b2 = t0, n1, n2, dot, mu;
    for (int step = 0; step < 64; ++step) {
      n1 = a1 * a1 + b1 * b1;
      n2 = a2 * a2 + b2 * b2;
      if (n1 > n2) {
        std::swap(a1, a2);
        std::swap(b1, b2);
        std::swap(n1, n2);
      }
      if (NTL::IsZero(n1)) return std::nullopt;
      dot = a1 * a2 + b1 * b2;
      // μ = round(dot / n1).
      mu = 2 * dot + n1;
      NTL::div(mu, mu, 2 * n1);
      if (NTL::IsZero(mu)) break;
      a2 -= mu * a1;
      b2 -= mu * b1;
    }
    const long half_bits = (NTL::NumBits(p) + 1) / 2;
    long widest = 0;
    for (const BigInt* v : {&a1, &b1, &a2, &b2}) widest = std::max(widest, NTL::NumBits(*v));
    if (widest > half_bits + 8 || widest + 10 > 126) return std::nullopt;
    const sint128 u1 = to_s128(a1), v1 = to_s128(b1), u2 = to_s128(a2), v2 = to_s128(b2);

    // Sieve primes: the known factor-base primes from 5 on, with their roots.
    // 512 × 128 cells: measured at 128 bits (CPU per further log) against
    // 512 × 256 (1.5× slower), 512 × 64 (2×) and 256 × 128 (1.5×).
    constexpr std::int32_t half_width = 256;        // i in [−256, 256)
    constexpr std::int32_t width = 2 * half_width;  // cells per row
    constexpr std::int32_t rows = 128;              // j in [1, 128]
    const std::uint32_t n = static_cast<std::uint32_t>(t.divisors_.size());
    std::vector<std::uint32_t> prime(n), step_a(n), step_b(n), next_a(n), next_b(n);
    std::vector<std::uint8_t> logp(n);
    std::uint32_t used = 0;
    auto residue = [](sint128 v, std::uint64_t l) {
      const sint128 m = v % static_cast<sint128>(l);
      return static_cast<std::uint64_t>(m < 0 ? m + static_cast<sint128>(l) : m);
    };
    auto inverse = [](std::uint64_t v, std::uint64_t l) {  // v⁻¹ mod l, v ≠ 0
      std::int64_t r0 = static_cast<std::int64_t>(l), r1 = static_cast<std::int64_t>(v);
      std::int64_t s0 = 0, s1 = 1;
      while (r1 != 0) {
        const std::int64_t qq = r0 / r1;
        std::tie(r0, r1) = std::make_pair(r1, r0 - qq * r1);
        std::tie(s0, s1) = std::make_pair(s1, s0 - qq * s1);
      }
      return static_cast<std::uint64_t>(s0 < 0 ? s0 + static_cast<std::int64_t>(l) : s0);
    };
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint64_t l = t.primes_[k];
      if (l < 5) continue;
      const std::uint64_t cu1 = residue(u1, l), cv1 = residue(v1, l);
      if (cu1 == 0 || cv1 == 0) continue;  // a whole row class instead: rare, skipped
      // i ≡ −j·u2/u1 (mod ℓ): the step from row to row, and row 1's cell.
      const std::uint64_t sa = (l - residue(u2, l) * inverse(cu1, l) % l) % l;
      const std::uint64_t sb = (l - residue(v2, l) * inverse(cv1, l) % l) % l;
      prime[used] = static_cast<std::uint32_t>(l);
      step_a[used] = static_cast<std::uint32_t>(sa);
      step_b[used] = static_cast<std::uint32_t>(sb);
      next_a[used] = static_cast<std::uint32_t>((sa + half_width) % l);
      next_b[used] = static_cast<std::uint32_t>((sb + half_width) % l);
      logp[used] = static_cast<std::uint8_t>(std::lround(std::log2(static_cast<double>(l))));
      ++used;
    }
    if (meter) {
      meter->spend(units(1, rate.trial) + units(2.0 * used, rate.lattice_prime) +
                   units(2.0 * width * rows, rate.lattice_cell));
    }
    // A side passes when its log sum reaches log2|value| − slack: the cofactor left
    // may be one known prime, plus rounding and the unsieved 2, 3 and prime powers.
    const double slack = std::log2(static_cast<double>(t.max_prime_)) + 5.0;
    // The whole region at once, one prime at a time over all rows (64 KB a side):
    // most primes exceed the row width and hit a row at most once, so a tight loop
    // per prime beats revisiting every prime in every row.
    std::vector<std::uint8_t> region_a(static_cast<std::size_t>(width) * rows, 0);
    std::vector<std::uint8_t> region_b(region_a.size(), 0);
    auto sieve_side = [&](std::uint8_t* region, std::uint32_t l, std::uint8_t lg, std::uint32_t pos,
                          std::uint32_t step) {
      std::uint8_t* row = region;
      if (l < static_cast<std::uint32_t>(width)) {
        for (std::int32_t j = 0; j < rows; ++j, row += width) {
          for (std::uint32_t i = pos; i < static_cast<std::uint32_t>(width); i += l) row[i] += lg;
          pos += step;
          if (pos >= l) pos -= l;
        }
      } else if (step == 0) {  // i ≡ 0: the middle cell of every row
        for (std::int32_t j = 0; j < rows; ++j, row += width) row[half_width] += lg;
      } else {
        // ℓ ≥ width: the hits form the lattice {(i, j): i ≡ step·j (mod ℓ)} met by a
        // strip; walk from hit to hit (Franke–Kleinjung, "Continued fractions and
        // lattice sieving", 2005) with the basis (α, β), (γ, δ), β, δ > 0,
        // −W < α ≤ 0 ≤ γ < W, γ − α ≥ W: the next hit after x is x + α if that
        // stays ≥ 0, else x + γ if that stays < W, else x + α + γ. Starts from the
        // hit (i, j) = (0, 0) just outside the region.
        std::int64_t al = -static_cast<std::int64_t>(l), be = 0, ga = step, de = 1;
        const std::int64_t w = width;
        for (;;) {
          if (ga < w) {
            const std::int64_t k = (-w - al) / ga + 1;
            al += k * ga;
            be += k * de;
            break;
          }
          std::int64_t k = -al / ga;
          al += k * ga;
          be += k * de;
          if (-al < w) {
            k = (ga - w) / -al + 1;
            ga += k * al;
            de += k * be;
            break;
          }
          k = ga / -al;
          ga += k * al;
          de += k * be;
        }
        std::int64_t x = half_width, j = 0;
        for (;;) {
          if (x >= -al) {
            x += al;
            j += be;
          } else if (x + ga < w) {
            x += ga;
            j += de;
          } else {
            x += al + ga;
            j += be + de;
          }
          if (j > rows) break;
          region[static_cast<std::size_t>(j - 1) * width + static_cast<std::size_t>(x)] += lg;
        }
      }
    };
    for (std::uint32_t k = 0; k < used; ++k) {
      sieve_side(region_a.data(), prime[k], logp[k], next_a[k], step_a[k]);
      sieve_side(region_b.data(), prime[k], logp[k], next_b[k], step_b[k]);
    }
    constexpr std::int32_t block = 32;
    std::uint8_t need_a[width / block], need_b[width / block];
    const double du1 = static_cast<double>(u1), du2 = static_cast<double>(u2);
    const double dv1 = static_cast<double>(v1), dv2 = static_cast<double>(v2);
    std::vector<std::pair<std::uint32_t, std::int32_t>> s;
    for (std::int32_t j = 1; j <= rows; ++j) {
      const std::uint8_t* la = region_a.data() + static_cast<std::size_t>(j - 1) * width;
      const std::uint8_t* lb = region_b.data() + static_cast<std::size_t>(j - 1) * width;
      // Thresholds per block of cells: the value is linear in i, so its largest
      // size over a block is at an end.
      auto need = [&](double c1, double c2, std::int32_t lo) {
        const double x0 = std::abs((lo - half_width) * c1 + j * c2);
        const double x1 = std::abs((lo + block - 1 - half_width) * c1 + j * c2);
        const double bits = std::log2(std::max({x0, x1, 2.0})) - slack;
        return static_cast<std::uint8_t>(std::clamp(bits, 0.0, 255.0));
      };
      for (std::int32_t b = 0; b < width / block; ++b) {
        need_a[b] = need(du1, du2, b * block);
        need_b[b] = need(dv1, dv2, b * block);
      }
      for (std::int32_t i = 0; i < width; ++i) {
        if (la[i] < need_a[i / block] || lb[i] < need_b[i / block]) continue;
        const sint128 ii = i - half_width;
        const sint128 a = ii * u1 + j * u2;
        const sint128 b = ii * v1 + j * v2;
        if (a == 0 || b == 0) continue;
        if (meter) meter->spend(units(1, rate.survivor));
        s.clear();
        const std::uint64_t bound = t.params_.smoothness_bound;
        if (split(t, static_cast<uint128>(a < 0 ? -a : a), 1, s, bound) &&
            split(t, static_cast<uint128>(b < 0 ? -b : b), -1, s, bound)) {
          return s;
        }
      }
    }
    return std::vector<std::pair<std::uint32_t, std::int32_t>>{};
  }

  static IndexCalculusTable build(const Group& group, const BigInt& g,
                                  const IndexCalculusOptions& options, WorkMeter* meter);
};

void IndexCalculusTable::index_primes() {
  index_of_.clear();
  index_of_.reserve(primes_.size() * 2);
  for (std::uint32_t i = 0; i < primes_.size(); ++i) index_of_.emplace(primes_[i], i);
  max_prime_ = primes_.empty() ? 1 : primes_.back();
  divisors_.clear();
  for (const std::uint64_t prime : primes_) {
    if (prime > params_.smoothness_bound) break;
    Divisor d;
    if (prime % 2 == 1) {
      std::uint64_t inv = prime;  // 3 bits; each Newton step doubles them
      for (int k = 0; k < 5; ++k) inv *= 2 - prime * inv;
      uint128 inv2 = inv;
      inv2 *= 2 - prime * inv2;  // 128 bits
      d.inv64 = inv;
      d.limit64 = ~std::uint64_t{0} / prime;
      d.inv128 = inv2;
      d.limit128 = ~uint128{0} / prime;
    }
    divisors_.push_back(d);
  }
}

IndexCalculusTable IndexCalculusBuilder::build(const Group& group, const BigInt& g,
                                               const IndexCalculusOptions& options,
                                               WorkMeter* meter) {
  const auto started = std::chrono::steady_clock::now();
  const BigInt& p = group.p();
  group.check_element(g, "index calculus", "g");
  const long bits = NTL::NumBits(p);
  if (bits < 17 || bits > 200) {
    throw std::domain_error(fmt::format("index calculus needs 2^16 < p < 2^200; p = {} has {} bits",
                                        to_string(p), bits));
  }
  if (options.threads < 1) {
    throw std::invalid_argument(
        fmt::format("index calculus: threads = {} must be at least 1", options.threads));
  }
  IndexCalculusTable t;
  t.p_ = p;
  t.g_ = g;
  const std::uint64_t work_at_start = meter ? meter->used() : 0;
  for (const PrimePower& pp : group.element_order_factorization(g)) {
    if (pp.exponent == 1 && NTL::NumBits(pp.prime) >= options.min_part_bits && pp.prime > 2) {
      t.parts_.push_back(pp.prime);
    }
  }
  if (t.parts_.empty()) {
    throw std::domain_error(fmt::format(
        "index calculus: the order of g = {} mod p = {} has no prime factor of at least {} bits "
        "(exponent 1) to cover; use pohlig-hellman",
        to_string(g), to_string(p), options.min_part_bits));
  }
  IndexCalculusParams params = default_index_calculus_params(bits);
  if (options.params.smoothness_bound != 0)
    params.smoothness_bound = options.params.smoothness_bound;
  if (options.params.sieve_width != 0) params.sieve_width = options.params.sieve_width;
  if (options.params.large_prime_bound != 0)
    params.large_prime_bound = options.params.large_prime_bound;
  if (params.smoothness_bound < 30 || params.smoothness_bound > (1U << 28) ||
      params.sieve_width < 16 || params.sieve_width > (1U << 26)) {
    throw std::invalid_argument(fmt::format(
        "index calculus: smoothness bound {} or sieve width {} out of range [30, 2^28], [16, 2^26]",
        params.smoothness_bound, params.sieve_width));
  }
  const std::uint64_t b = params.smoothness_bound;
  params.large_prime_bound = std::clamp<std::uint64_t>(params.large_prime_bound, b, b * b);
  t.params_ = params;
  const Rates& rate = rates_for(p);

  detail::SieveParams sp;
  sp.smoothness_bound = params.smoothness_bound;
  sp.width = params.sieve_width;
  sp.large_prime_bound = params.large_prime_bound;
  sp.lines_per_chunk = 16;
  const detail::LinearSieve sieve(p, sp);
  const auto& fb = sieve.factor_base();
  const std::uint32_t nfb = static_cast<std::uint32_t>(fb.size());
  const std::uint32_t width = params.sieve_width;
  std::vector<std::uint32_t> fb_index(params.smoothness_bound + 1, 0);
  for (std::uint32_t i = 0; i < nfb; ++i) fb_index[fb[i]] = i;

  // Columns: factor base [0, nfb), H + c at nfb + c, large primes after, numbered in
  // order of first appearance (chunk order, so deterministic).
  std::vector<detail::SparseRow> rows;
  std::unordered_map<std::uint64_t, std::uint32_t> large_column;
  std::vector<std::uint64_t> large_primes;
  auto add_relation = [&](const detail::SieveRelation& rel) {
    detail::SparseRow row;
    for (const auto& [prime, e] : rel.factors) {
      if (prime < params.smoothness_bound) {
        row.emplace_back(fb_index[prime], e);
      }
    }
    if (rel.c1 == rel.c2) {
      row.emplace_back(nfb + rel.c1, -2);
    } else {
      row.emplace_back(nfb + rel.c1, -1);
      row.emplace_back(nfb + rel.c2, -1);
    }
    if (!rel.factors.empty() && rel.factors.back().first >= params.smoothness_bound) {
      const auto& last = rel.factors.back();
      auto [it, inserted] = large_column.try_emplace(
          last.first, nfb + width + static_cast<std::uint32_t>(large_primes.size()));
      if (inserted) large_primes.push_back(last.first);
      row.emplace_back(it->second, last.second);
    }
    rows.push_back(std::move(row));
  };

  const std::uint32_t total_chunks = sieve.chunk_count();
  std::uint32_t next_chunk = 0;
  std::uint64_t checked_rows = 0;
  double margin = 0.05;
  auto enough = [&]() {
    if (rows.size() < nfb / 2 || rows.size() < checked_rows + checked_rows / 20 + 16) return false;
    checked_rows = rows.size();
    const auto [r, c] = detail::rows_and_columns_after_pruning(
        rows, nfb + width + static_cast<std::uint32_t>(large_primes.size()));
    return r >= c + 32 + static_cast<std::uint64_t>(margin * static_cast<double>(c)) && c > nfb / 2;
  };
  auto sieve_wave = [&]() {
    const std::uint32_t first = next_chunk;
    const std::uint32_t count = std::min(chunks_per_wave, total_chunks - first);
    std::vector<std::vector<detail::SieveRelation>> found(count);
    std::vector<detail::SieveWork> work(count);
    parallel_for(count, options.threads, [&](std::size_t k, int) {
      found[k] = sieve.sieve_chunk(first + static_cast<std::uint32_t>(k), work[k]);
    });
    // Charged and merged in chunk order: identical for any number of threads.
    const std::uint64_t before = meter ? meter->used() : 0;
    for (std::uint32_t k = 0; k < count; ++k) {
      if (meter) {
        meter->spend(units(static_cast<double>(work[k].cells), rate.cell) +
                     units(static_cast<double>(work[k].roots), rate.root) +
                     units(static_cast<double>(work[k].survivors), rate.survivor));
      }
      for (const auto& rel : found[k]) add_relation(rel);
    }
    if (meter) t.cost_.sieve_work += meter->used() - before;
    next_chunk += count;
  };

  std::vector<std::vector<std::optional<BigInt>>> solutions;
  detail::LinearAlgebraStats la;
  for (int attempt = 0;; ++attempt) {
    while (next_chunk < total_chunks && !enough()) {
      sieve_wave();
      if (options.progress) {
        options.progress(
            "sieve", std::min(1.0, static_cast<double>(rows.size()) / (1.2 * (nfb + 0.5 * width))));
      }
    }
    if (options.progress) options.progress("linear algebra", 0.0);
    const std::uint32_t columns = nfb + width + static_cast<std::uint32_t>(large_primes.size());
    solutions.clear();
    try {
      for (std::size_t k = 0; k < t.parts_.size(); ++k) {
        const BigInt& q = t.parts_[k];
        const BigInt cofactor = (p - 1) / q;
        std::uint32_t reference = 0;
        while (reference < nfb && power_mod(BigInt(fb[reference]), cofactor, p) == 1) ++reference;
        la = {};
        // The linear algebra is charged as it goes (at each progress report, every 64
        // columns or Wiedemann steps), so a budget stops it within one such step
        // instead of after the whole solve; the total is units(all operations), as
        // one charge at the end would be.
        std::uint64_t charged = 0;
        const auto charge_linear_algebra = [&] {
          if (!meter) return;
          const std::uint64_t due = units(static_cast<double>(la.field_operations), rate.field_op);
          if (due > charged) {
            const std::uint64_t step = due - charged;
            charged = due;
            meter->spend(step);
          }
        };
        solutions.push_back(detail::solve_relations_mod(
            rows, columns, reference, q, derive_seed(options.seed, k), options.threads, la,
            [&](double fraction) {
              charge_linear_algebra();
              if (options.progress) {
                options.progress("linear algebra", (k + fraction) / t.parts_.size());
              }
            }));
        charge_linear_algebra();
        auto& x = solutions.back();
        // Relations with a single unknown column give its log at once: this is how
        // most large primes (singletons, pruned before the linear algebra) get logs,
        // which widens the set the descents can split over. Wrong inputs give wrong
        // outputs, which the check below drops.
        for (int pass = 0; pass < 3; ++pass) {
          bool changed = false;
          BigInt sum;
          for (const detail::SparseRow& row : rows) {
            std::int64_t unknown = -1;
            std::int32_t unknown_coef = 0;
            int unknowns = 0;
            for (const auto& [c, e] : row) {
              if (!x[c]) {
                ++unknowns;
                unknown = c;
                unknown_coef = e;
              }
            }
            if (unknowns != 1 || NTL::IsZero(BigInt(unknown_coef) % q)) continue;
            sum = 0;
            for (const auto& [c, e] : row) {
              if (c != unknown) sum += *x[c] * e;
            }
            // unknown_coef·x_u + sum ≡ 0.
            x[unknown] = NTL::MulMod(NTL::NegateMod(sum % q, q),
                                     NTL::InvMod(BigInt(unknown_coef) % q, q), q);
            if (meter) meter->spend(units(static_cast<double>(row.size()), rate.field_op));
            changed = true;
          }
          if (!changed) break;
        }
        // Check every solved prime's log: ℓ^((p−1)/q) = γ^x with γ = reference^((p−1)/q).
        const BigInt gamma = power_mod(BigInt(fb[reference]), cofactor, p);
        std::optional<FixedBasePower> gamma_power;
        if (bits > 64) gamma_power.emplace(gamma, p, NTL::NumBits(q));
        if (meter && gamma_power) meter->spend(256 * gamma_power->cost());
        auto check = [&](std::uint64_t prime, std::optional<BigInt>& value) {
          if (!value) return;
          if (meter) {
            meter->spend(2 * static_cast<std::uint64_t>(NTL::NumBits(cofactor)) +
                         (gamma_power ? gamma_power->cost()
                                      : 2 * static_cast<std::uint64_t>(NTL::NumBits(q))));
          }
          const BigInt rhs = gamma_power ? (*gamma_power)(*value) : power_mod(gamma, *value, p);
          if (power_mod(from_u64(prime), cofactor, p) != rhs) value.reset();
        };
        for (std::uint32_t i = 0; i < nfb; ++i) check(fb[i], x[i]);
        for (std::size_t i = 0; i < large_primes.size(); ++i)
          check(large_primes[i], x[nfb + width + i]);
        std::uint64_t known = 0;
        for (std::uint32_t i = 0; i < nfb; ++i) known += x[i].has_value();
        if (known < nfb / 2) throw std::runtime_error("too few logs solved");
      }
      break;
    } catch (const std::runtime_error&) {
      if (next_chunk >= total_chunks || attempt >= 6) {
        throw std::runtime_error(fmt::format(
            "index calculus: the sieve (B = {}, C = {}) found too few relations for p = {}; "
            "raise the sieve width",
            params.smoothness_bound, width, to_string(p)));
      }
      margin = margin * 2 + 0.05;
      checked_rows = 0;
    }
  }

  // The table: primes known in every part, ascending, with logs relative to each
  // part's reference prime; then normalised by the log of g.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> known;  // (prime, column)
  auto known_everywhere = [&](std::uint32_t col) {
    return std::all_of(solutions.begin(), solutions.end(),
                       [&](const auto& x) { return x[col].has_value(); });
  };
  for (std::uint32_t i = 0; i < nfb; ++i) {
    if (known_everywhere(i)) known.emplace_back(fb[i], i);
  }
  for (std::size_t i = 0; i < large_primes.size(); ++i) {
    const auto col = static_cast<std::uint32_t>(nfb + width + i);
    if (known_everywhere(col)) known.emplace_back(large_primes[i], col);
  }
  std::sort(known.begin(), known.end());
  t.logs_.assign(t.parts_.size(), {});
  for (const auto& [prime, col] : known) {
    t.primes_.push_back(prime);
    for (std::size_t k = 0; k < t.parts_.size(); ++k) t.logs_[k].push_back(*solutions[k][col]);
  }
  t.index_primes();
  solutions.clear();

  if (options.progress) options.progress("descent", 0.0);
  const std::uint64_t descent_start = meter ? meter->used() : 0;
  // log(g): a descent of g^s gives s·log g.
  const auto [s, logs_of_power] = descend(t, BigInt(1), g, derive_seed(options.seed, 1000), meter);
  for (std::size_t k = 0; k < t.parts_.size(); ++k) {
    const BigInt& q = t.parts_[k];
    if (NTL::IsZero(s % q))
      throw std::logic_error("index calculus: descent exponent divisible by q");
    const BigInt log_g = NTL::MulMod(logs_of_power[k], NTL::InvMod(s % q, q), q);
    if (NTL::IsZero(log_g)) {
      throw std::logic_error(
          fmt::format("index calculus: internal error, log of g = {} vanishes mod q = {}",
                      to_string(g), to_string(q)));
    }
    const BigInt inv = NTL::InvMod(log_g, q);
    for (BigInt& v : t.logs_[k]) v = NTL::MulMod(v, inv, q);
  }
  t.cost_.work = meter ? meter->used() : 0;
  t.cost_.descent_work = t.cost_.work - descent_start;
  t.cost_.linear_algebra_work =
      descent_start - std::min(descent_start, t.cost_.sieve_work + work_at_start);
  t.cost_.factor_base = nfb;
  t.cost_.relations = rows.size();
  t.cost_.chunks = next_chunk;
  t.cost_.columns = la.columns_after_pruning;
  t.cost_.reduced_columns = la.reduced_columns;
  t.cost_.known_logs = t.primes_.size();
  t.cost_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (options.progress) options.progress("descent", 1.0);
  return t;
}

IndexCalculusTable IndexCalculusTable::build(const Group& group, const BigInt& g,
                                             const IndexCalculusOptions& options,
                                             detail::WorkMeter* meter) {
  WorkMeter local;
  return IndexCalculusBuilder::build(group, g, options, meter ? meter : &local);
}

std::vector<BigInt> IndexCalculusTable::part_logs(const BigInt& x, std::uint64_t seed,
                                                  detail::WorkMeter* meter) const {
  if (x < 1 || x >= p_) {
    throw std::domain_error(fmt::format("index calculus: x = {} outside [1, p-1] (p = {})",
                                        to_string(x), to_string(p_)));
  }
  auto [r, logs] = IndexCalculusBuilder::descend(*this, x, g_, seed, meter);
  // z = x·g^r, so log x = log z − r.
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    logs[k] = NTL::SubMod(logs[k], r % parts_[k], parts_[k]);
  }
  return logs;
}

void IndexCalculusTable::save(const std::filesystem::path& path) const {
  std::ostringstream out;
  out << file_magic << ' ' << file_version << '\n';
  out << "p " << p_ << '\n' << "g " << g_ << '\n';
  out << "params " << params_.smoothness_bound << ' ' << params_.sieve_width << ' '
      << params_.large_prime_bound << '\n';
  out << "cost " << cost_.work << ' ' << cost_.factor_base << ' ' << cost_.relations << ' '
      << cost_.chunks << ' ' << cost_.columns << ' ' << cost_.reduced_columns << ' '
      << cost_.known_logs << ' ' << fmt::format("{:.6f}", cost_.seconds) << '\n';
  out << "parts " << parts_.size() << '\n';
  for (const BigInt& q : parts_) out << q << '\n';
  out << "primes " << primes_.size() << '\n';
  for (std::size_t i = 0; i < primes_.size(); ++i) {
    out << primes_[i];
    for (std::size_t k = 0; k < parts_.size(); ++k) out << ' ' << logs_[k][i];
    out << '\n';
  }
  std::string body = out.str();
  body += "checksum " + hex64(fnv1a(body)) + "\n";
  write_file_atomically(path, body);
}

IndexCalculusTable IndexCalculusTable::load(const std::filesystem::path& path, const Group& group,
                                            const BigInt& g) {
  const std::string name = path.string();
  std::string text;
  try {
    text = read_file(path);  // regular files only: a FIFO would block forever
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(
        fmt::format("cannot open precomputation file '{}' ({})", name, e.what()));
  }
  auto corrupt = [&](const std::string& why) {
    return std::invalid_argument(
        fmt::format("precomputation file '{}' is corrupt or not a pqrl table ({})", name, why));
  };
  const auto checksum_at = text.rfind("checksum ");
  if (text.rfind(file_magic, 0) != 0) throw corrupt("no pqrl-index-calculus header");
  {
    std::istringstream head(text);
    std::string magic;
    int version = 0;
    head >> magic >> version;
    if (version != file_version) {
      throw std::invalid_argument(
          fmt::format("precomputation file '{}' has format version {}, this pqrl reads version {}",
                      name, version, file_version));
    }
  }
  if (checksum_at == std::string::npos) throw corrupt("no checksum");
  const std::string body = text.substr(0, checksum_at);
  std::string stored = text.substr(checksum_at + 9);
  while (!stored.empty() && (stored.back() == '\n' || stored.back() == '\r')) stored.pop_back();
  if (stored != hex64(fnv1a(body))) throw corrupt("checksum mismatch");

  std::istringstream s(body);
  std::string word;
  int version = 0;
  IndexCalculusTable t;
  auto expect = [&](const char* key) {
    if (!(s >> word) || word != key) throw corrupt(fmt::format("expected '{}'", key));
  };
  s >> word >> version;
  expect("p");
  if (!(s >> t.p_)) throw corrupt("bad p");
  expect("g");
  if (!(s >> t.g_)) throw corrupt("bad g");
  if (t.p_ != group.p()) {
    throw std::invalid_argument(fmt::format("precomputation file '{}' is for p = {}, not p = {}",
                                            name, to_string(t.p_), to_string(group.p())));
  }
  if (t.g_ != g) {
    throw std::invalid_argument(fmt::format("precomputation file '{}' is for g = {}, not g = {}",
                                            name, to_string(t.g_), to_string(g)));
  }
  expect("params");
  if (!(s >> t.params_.smoothness_bound >> t.params_.sieve_width >> t.params_.large_prime_bound)) {
    throw corrupt("bad params");
  }
  expect("cost");
  if (!(s >> t.cost_.work >> t.cost_.factor_base >> t.cost_.relations >> t.cost_.chunks >>
        t.cost_.columns >> t.cost_.reduced_columns >> t.cost_.known_logs >> t.cost_.seconds)) {
    throw corrupt("bad cost");
  }
  std::size_t n_parts = 0;
  expect("parts");
  if (!(s >> n_parts) || n_parts == 0 || n_parts > 64) throw corrupt("bad part count");
  t.parts_.resize(n_parts);
  for (BigInt& q : t.parts_) {
    if (!(s >> q) || q < 3 || !NTL::IsZero((t.p_ - 1) % q)) throw corrupt("bad part");
  }
  std::size_t n_primes = 0;
  expect("primes");
  if (!(s >> n_primes) || n_primes == 0 || n_primes > (std::size_t{1} << 28))
    throw corrupt("bad prime count");
  t.primes_.resize(n_primes);
  t.logs_.assign(n_parts, std::vector<BigInt>(n_primes));
  for (std::size_t i = 0; i < n_primes; ++i) {
    if (!(s >> t.primes_[i]) || (i > 0 && t.primes_[i] <= t.primes_[i - 1]))
      throw corrupt("bad prime");
    for (std::size_t k = 0; k < n_parts; ++k) {
      if (!(s >> t.logs_[k][i]) || t.logs_[k][i] < 0 || t.logs_[k][i] >= t.parts_[k]) {
        throw corrupt("bad log");
      }
    }
  }
  if (s >> word) throw corrupt("trailing data");
  // A checksum catches accidents; a sample of logs checked against g catches a
  // consistent file with wrong numbers (every log is verified again on use).
  Rng rng(fnv1a(body));
  for (int k = 0; k < 16; ++k) {
    const std::size_t i = uniform_below(rng, n_primes);
    for (std::size_t part = 0; part < n_parts; ++part) {
      const BigInt cofactor = (t.p_ - 1) / t.parts_[part];
      const BigInt lhs = power_mod(from_u64(t.primes_[i]), cofactor, t.p_);
      const BigInt rhs = power_mod(power_mod(g, cofactor, t.p_), t.logs_[part][i], t.p_);
      if (lhs != rhs) throw corrupt(fmt::format("the log of {} is wrong", t.primes_[i]));
    }
  }
  t.index_primes();
  return t;
}

}  // namespace pqrl::dlp
