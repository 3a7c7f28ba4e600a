#include "pqrl/dlp/dlog.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "pqrl/core/int128.hpp"
#include "pqrl/dlp/index_calculus.hpp"
#include "pqrl/dlp/montgomery.hpp"
#include "pqrl/dlp/work.hpp"

namespace pqrl::dlp {

namespace {

// Counts group operations against a limit (unlimited for dlog()); throws
// detail::BudgetExhausted, caught by solve_dlog only.
using OpCounter = detail::WorkMeter;
using detail::BudgetExhausted;

constexpr std::uint64_t hash_multiplier = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t bsgs_max_order_bits = 44;  // ⌈√n⌉ ≤ 2^22 table entries
constexpr std::uint64_t ph_bsgs_prime_bits = 36;   // prime parts below 2^36 go to BSGS

long bits_of(std::uint64_t v) { return v == 0 ? 0 : 64 - __builtin_clzll(v); }

// ---------------------------------------------------------------------------
// Element arithmetic: the fast path (Montgomery words) and the generic one (NTL).
// Both expose the same small interface, so the solvers below are written once.

class MontArith {
 public:
  using Elem = std::uint64_t;
  explicit MontArith(std::uint64_t p) : m_(p) {}
  Elem one() const { return m_.one(); }
  Elem mul(Elem a, Elem b) const { return m_.mul(a, b); }
  Elem pow(Elem a, std::uint64_t e) const { return m_.pow(a, e); }
  Elem pow(Elem a, const BigInt& e) const { return m_.pow(a, to_u64(e)); }
  // Montgomery form is one-to-one, so the representation itself is an exact key.
  static std::uint64_t key(Elem a) { return a; }
  static constexpr bool exact_key = true;
  Elem from_big(const BigInt& x) const { return m_.to_mont(to_u64(x)); }
  BigInt to_big(Elem a) const { return from_u64(m_.from_mont(a)); }

 private:
  detail::Montgomery m_;
};

class BigArith {
 public:
  using Elem = BigInt;
  explicit BigArith(const BigInt& p) : p_(p) {}
  Elem one() const { return BigInt(1); }
  Elem mul(const Elem& a, const Elem& b) const { return NTL::MulMod(a, b, p_); }
  Elem pow(const Elem& a, std::uint64_t e) const { return NTL::PowerMod(a, from_u64(e), p_); }
  Elem pow(const Elem& a, const BigInt& e) const { return NTL::PowerMod(a, e, p_); }
  // The low 64 bits: a hash, not an identity, so matches are confirmed by comparison.
  static std::uint64_t key(const Elem& a) {
    return static_cast<std::uint64_t>(NTL::trunc_long(a, 64));
  }
  static constexpr bool exact_key = false;
  Elem from_big(const BigInt& x) const { return x; }
  BigInt to_big(const Elem& a) const { return a; }

 private:
  BigInt p_;
};

// Exponent arithmetic mod n for the walks: machine words when n < 2^64.
inline void add_mod(std::uint64_t& a, std::uint64_t b, std::uint64_t n) {
  a += b;
  if (a < b || a >= n) a -= n;  // a < b: the sum wrapped past 2^64 (n > 2^63)
}
inline void add_mod(BigInt& a, const BigInt& b, const BigInt& n) { NTL::AddMod(a, a, b, n); }
inline std::uint64_t random_exponent(Rng& rng, std::uint64_t n) { return uniform_below(rng, n); }
inline BigInt random_exponent(Rng& rng, const BigInt& n) { return random_below(rng, n); }
inline BigInt to_big_exponent(std::uint64_t e) { return from_u64(e); }
inline const BigInt& to_big_exponent(const BigInt& e) { return e; }
inline long exponent_bits(std::uint64_t e) { return bits_of(e); }
inline long exponent_bits(const BigInt& e) { return NTL::NumBits(e); }

template <class Arith, class E>
typename Arith::Elem counted_pow(const Arith& ar, const typename Arith::Elem& a, const E& e,
                                 OpCounter& ops) {
  ops.spend(2 * static_cast<std::uint64_t>(exponent_bits(e)));
  return ar.pow(a, e);
}

// ---------------------------------------------------------------------------
// Baby-step giant-step in <gamma> of order n (h ∈ <gamma> is a precondition).

// Open-addressing multimap key → baby-step index, sized for `entries`.
class BabyTable {
 public:
  explicit BabyTable(std::uint64_t entries) {
    long bits = 1;
    while ((std::uint64_t{1} << bits) < 2 * entries) ++bits;
    shift_ = 64 - bits;
    mask_ = (std::uint64_t{1} << bits) - 1;
    keys_.assign(mask_ + 1, 0);
    values_.assign(mask_ + 1, 0);
  }
  void insert(std::uint64_t key, std::uint32_t j) {
    std::uint64_t slot = (key * hash_multiplier) >> shift_;
    while (values_[slot] != 0) slot = (slot + 1) & mask_;
    keys_[slot] = key;
    values_[slot] = j + 1;  // 0 marks an empty slot
  }
  // Calls visit(j) for every j stored under `key` until visit returns true.
  template <class Visit>
  bool find(std::uint64_t key, Visit&& visit) const {
    for (std::uint64_t slot = (key * hash_multiplier) >> shift_; values_[slot] != 0;
         slot = (slot + 1) & mask_) {
      if (keys_[slot] == key && visit(values_[slot] - 1)) return true;
    }
    return false;
  }

 private:
  int shift_ = 63;
  std::uint64_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
};

template <class Arith>
std::uint64_t bsgs(const Arith& ar, const typename Arith::Elem& gamma,
                   const typename Arith::Elem& h, std::uint64_t n, OpCounter& ops) {
  using Elem = typename Arith::Elem;
  std::uint64_t m = 1;
  while (static_cast<uint128>(m) * m < n) ++m;  // ⌈√n⌉ (n ≤ 2^44, so at most 2^22 steps)
  // Baby steps first would cost m operations even when h is an early giant step;
  // the budget is charged as the work happens.
  BabyTable table(m);
  Elem cur = ar.one();
  for (std::uint64_t j = 0; j < m; ++j) {
    table.insert(Arith::key(cur), static_cast<std::uint32_t>(j));
    cur = ar.mul(cur, gamma);
  }
  ops.spend(m);
  const Elem giant = counted_pow(ar, gamma, (n - m % n) % n, ops);  // gamma^{-m}
  Elem y = h;
  for (std::uint64_t i = 0; i <= m; ++i) {
    std::uint64_t answer = 0;
    const bool found = table.find(Arith::key(y), [&](std::uint32_t j) {
      const std::uint64_t candidate =
          static_cast<std::uint64_t>((static_cast<uint128>(i) * m + j) % n);
      if constexpr (Arith::exact_key) {
        answer = candidate;
        return true;
      } else {
        if (counted_pow(ar, gamma, candidate, ops) != h) return false;
        answer = candidate;
        return true;
      }
    });
    if (found) return answer;
    y = ar.mul(y, giant);
    ops.spend(1);
  }
  throw std::logic_error("dlog: baby-step giant-step found no log of an element of <g>");
}

// ---------------------------------------------------------------------------
// Pollard rho in <gamma> of order n: Teske's r-adding walk with r = 32 (close to a
// random walk: one multiplication per step) and distinguished points (about one
// in 2^k), so a collision is detected about 2^k steps after it happens, with
// only ~√n/2^k points stored. Several independent walks advance in lockstep: one
// walk is a chain of dependent multiplications (latency-bound), interleaved walks
// keep the multiplier busy. A walk does not track its exponents per step; it
// counts how often each multiplier was used and folds the counts into (a, b) at
// distinguished points only. Never ends without an answer: a useless collision
// (equal b) or a walk caught in a cycle without distinguished points restarts
// that walk from a fresh random point.

inline std::uint64_t walk_hash(std::uint64_t key) { return key * hash_multiplier; }

// All y ∈ [0, n) with db·y ≡ da (mod n) when there are at most 2^16 of them.
std::vector<BigInt> solve_linear_congruence(const BigInt& db, const BigInt& da, const BigInt& n) {
  const BigInt d = NTL::GCD(db, n);
  if (d > 65536 || !NTL::IsZero(da % d)) return {};
  const BigInt n_d = n / d;
  const BigInt y0 = NTL::MulMod((da / d) % n_d, NTL::InvMod((db / d) % n_d, n_d), n_d);
  std::vector<BigInt> result;
  for (BigInt k(0); k < d; ++k) result.push_back(y0 + k * n_d);
  return result;
}

// a += c·m (mod n) for a count c.
inline void add_multiple(std::uint64_t& a, std::uint32_t c, std::uint64_t m, std::uint64_t n) {
  add_mod(a, static_cast<std::uint64_t>(static_cast<uint128>(c) * m % n), n);
}
inline void add_multiple(BigInt& a, std::uint32_t c, const BigInt& m, const BigInt& n) {
  add_mod(a, NTL::MulMod(BigInt(c) % n, m, n), n);
}

template <class Arith, class E>
E rho(const Arith& ar, const typename Arith::Elem& gamma, const typename Arith::Elem& h, const E& n,
      Rng& rng, OpCounter& ops) {
  using Elem = typename Arith::Elem;
  // Tiny groups: exhaustive search is cheaper than setting up walks.
  if (exponent_bits(n) <= 8) {
    Elem cur = ar.one();
    for (E k = E(0); k < n; ++k) {
      if (cur == h) return k;
      cur = ar.mul(cur, gamma);
      ops.spend(1);
    }
    throw std::logic_error("dlog: exhaustive search found no log of an element of <g>");
  }
  constexpr int r = 32;     // multipliers (index: the top 5 bits of the hash)
  constexpr int walks = 8;  // interleaved walks
  const int dp_bits = static_cast<int>(std::min<long>(exponent_bits(n) / 4, 20));
  const std::uint64_t dp_mask = (std::uint64_t{1} << dp_bits) - 1;
  const std::uint64_t max_without_dp = std::uint64_t{32} << dp_bits;  // < 2^32: counts fit 32 bits
  std::array<Elem, r> multiplier;
  std::array<E, r> mul_a;
  std::array<E, r> mul_b;
  for (int k = 0; k < r; ++k) {
    mul_a[k] = random_exponent(rng, n);
    mul_b[k] = random_exponent(rng, n);
    multiplier[k] =
        ar.mul(counted_pow(ar, gamma, mul_a[k], ops), counted_pow(ar, h, mul_b[k], ops));
  }
  struct Walk {
    E a;  // x = gamma^(a + Σ counts·mul_a) · h^(b + Σ counts·mul_b)
    E b;
    std::array<std::uint32_t, r> counts{};
    std::uint64_t since_dp = 0;
  };
  std::array<Walk, walks> walk;
  std::array<Elem, walks> x;
  std::array<std::uint64_t, walks> hv{};
  auto start = [&](int w) {
    walk[w].a = random_exponent(rng, n);
    walk[w].b = random_exponent(rng, n);
    walk[w].counts.fill(0);
    walk[w].since_dp = 0;
    x[w] = ar.mul(counted_pow(ar, gamma, walk[w].a, ops), counted_pow(ar, h, walk[w].b, ops));
    hv[w] = walk_hash(Arith::key(x[w]));
  };
  for (int w = 0; w < walks; ++w) start(w);
  struct Point {
    Elem x;
    E a;
    E b;
  };
  std::unordered_map<std::uint64_t, Point> distinguished;
  const BigInt n_big = to_big_exponent(n);
  while (true) {
    // Rounds (one step of every walk) until some walk is at a distinguished point,
    // capped so that no walk passes max_without_dp and the budget is charged exactly.
    std::uint64_t cap = max_without_dp;
    for (const Walk& wk : walk) cap = std::min(cap, max_without_dp - wk.since_dp);
    const std::uint64_t rounds_left = ops.remaining() / walks + 1;  // one round past the budget
    cap = std::min(cap, rounds_left);
    std::uint64_t rounds = 0;
    bool any_dp = false;
    do {
      for (int w = 0; w < walks; ++w) {
        const int k = static_cast<int>(hv[w] >> 59);
        x[w] = ar.mul(x[w], multiplier[k]);
        ++walk[w].counts[k];
        hv[w] = walk_hash(Arith::key(x[w]));
        any_dp |= (hv[w] & dp_mask) == 0;
      }
      ++rounds;
    } while (!any_dp && rounds < cap);
    ops.spend(rounds * walks);
    for (int w = 0; w < walks; ++w) {
      Walk& wk = walk[w];
      wk.since_dp += rounds;
      if ((hv[w] & dp_mask) != 0) {
        if (wk.since_dp >= max_without_dp) start(w);  // cycling without distinguished points
        continue;
      }
      for (int k = 0; k < r; ++k) {
        if (wk.counts[k] == 0) continue;
        add_multiple(wk.a, wk.counts[k], mul_a[k], n);
        add_multiple(wk.b, wk.counts[k], mul_b[k], n);
        wk.counts[k] = 0;
      }
      wk.since_dp = 0;
      auto [it, inserted] = distinguished.try_emplace(Arith::key(x[w]), Point{x[w], wk.a, wk.b});
      if (inserted) continue;
      const Point& other = it->second;
      if (!(other.x == x[w])) continue;  // two distinct elements with one hash (generic path only)
      // x = gamma^a h^b = gamma^a' h^b', so (b − b')·log h ≡ a' − a (mod n).
      if (!(other.b == wk.b)) {
        const BigInt db = (to_big_exponent(wk.b) - to_big_exponent(other.b)) % n_big;
        const BigInt da = (to_big_exponent(other.a) - to_big_exponent(wk.a)) % n_big;
        for (const BigInt& y : solve_linear_congruence(db, da, n_big)) {
          if (counted_pow(ar, gamma, y, ops) == h) {
            if constexpr (std::is_same_v<E, std::uint64_t>) {
              return to_u64(y);
            } else {
              return y;
            }
          }
        }
      }
      start(w);  // a useless collision (same b, or too many candidates): walk afresh
    }
  }
}

// ---------------------------------------------------------------------------
// Pohlig–Hellman over the factorization of n = ord(g).

template <class Arith>
BigInt prime_order_log(const Arith& ar, const typename Arith::Elem& gamma,
                       const typename Arith::Elem& h, const BigInt& q, DlogMethod method, Rng& rng,
                       OpCounter& ops) {
  if (h == ar.one()) return BigInt(0);
  const bool use_bsgs =
      method == DlogMethod::bsgs ||
      (method != DlogMethod::rho && NTL::NumBits(q) <= static_cast<long>(ph_bsgs_prime_bits));
  if (use_bsgs) {
    if (NTL::NumBits(q) > static_cast<long>(bsgs_max_order_bits)) {
      throw std::domain_error(
          fmt::format("dlog: baby-step giant-step on the prime order {} needs more than "
                      "2^22 table entries "
                      "(order limit 2^44); use rho",
                      to_string(q)));
    }
    return from_u64(bsgs(ar, gamma, h, to_u64(q), ops));
  }
  if (NTL::NumBits(q) <= 64) return from_u64(rho(ar, gamma, h, to_u64(q), rng, ops));
  return rho(ar, gamma, h, q, rng, ops);
}

// Logs mod q of the parts that index calculus solved (prime q → log_g x mod q).
using KnownParts = std::map<BigInt, BigInt, bool (*)(const BigInt&, const BigInt&)>;
bool less_big(const BigInt& a, const BigInt& b) { return a < b; }

template <class Arith>
BigInt pohlig_hellman(const Arith& ar, const typename Arith::Elem& g, const typename Arith::Elem& x,
                      const Factorization& order_factorization, DlogMethod part_method,
                      const KnownParts& known, Rng& rng, OpCounter& ops) {
  using Elem = typename Arith::Elem;
  const BigInt n = product(order_factorization);
  BigInt y(0);
  BigInt modulus(1);
  for (const PrimePower& pp : order_factorization) {
    const BigInt& q = pp.prime;
    const BigInt qe = NTL::power(q, pp.exponent);
    BigInt digits_value(0);
    if (auto it = known.find(q); it != known.end() && pp.exponent == 1) {
      digits_value = it->second;
    } else {
      const Elem g_q = counted_pow(ar, g, n / qe, ops);  // order q^e
      const Elem x_q = counted_pow(ar, x, n / qe, ops);
      const Elem gamma = counted_pow(ar, g_q, qe / q, ops);  // order q
      // Digits of log_{g_q} x_q in base q, lowest first.
      BigInt q_k(1);
      for (long k = 0; k < pp.exponent; ++k) {
        const Elem shifted = ar.mul(x_q, counted_pow(ar, g_q, (qe - digits_value) % qe, ops));
        const Elem h_k = counted_pow(ar, shifted, qe / (q_k * q), ops);
        const BigInt d = prime_order_log(ar, gamma, h_k, q, part_method, rng, ops);
        digits_value += d * q_k;
        q_k *= q;
      }
    }
    // CRT: y ≡ digits_value (mod q^e) and the previous y (mod `modulus`).
    const BigInt t = NTL::MulMod((digits_value - y) % qe, NTL::InvMod(modulus % qe, qe), qe);
    y += modulus * t;
    modulus *= qe;
  }
  return y % n;
}

template <class Arith>
BigInt solve(const Arith& ar, const BigInt& g, const BigInt& x,
             const Factorization& order_factorization, DlogMethod method, DlogMethod part_method,
             const KnownParts& known, std::uint64_t seed, OpCounter& ops) {
  Rng rng(seed);
  const auto ge = ar.from_big(g);
  const auto xe = ar.from_big(x);
  const BigInt n = product(order_factorization);
  switch (method) {
    case DlogMethod::bsgs:
      if (NTL::NumBits(n) > static_cast<long>(bsgs_max_order_bits)) {
        throw std::domain_error(
            fmt::format("dlog: baby-step giant-step on the order {} of g needs more "
                        "than 2^22 table entries "
                        "(order limit 2^44); use rho or pohlig-hellman",
                        to_string(n)));
      }
      return from_u64(bsgs(ar, ge, xe, to_u64(n), ops));
    case DlogMethod::rho:
      if (NTL::NumBits(n) <= 64) return from_u64(rho(ar, ge, xe, to_u64(n), rng, ops));
      return rho(ar, ge, xe, n, rng, ops);
    case DlogMethod::automatic:
    case DlogMethod::pohlig_hellman:
    case DlogMethod::index_calculus:
      return pohlig_hellman(ar, ge, xe, order_factorization, part_method, known, rng, ops);
  }
  throw std::invalid_argument("dlog: unknown method");
}

// The crossover rule of `automatic` (dlp/README.md, "Crossover"): expected CPU
// seconds on one core of the project VM. Index calculus: measured medians of a
// first log (precomputation included) on safe primes, interpolated geometrically
// in bits(p). Rho: 1.5·√q steps (the measured median work over √q) at 1.8 ns a step
// on the Montgomery path (p < 2^64) and about 60 ns on NTL integers.
double index_calculus_expected_seconds(long bits) {
  struct Point {
    double bits, seconds;
  };
  static constexpr Point measured[] = {{32, 0.005}, {40, 0.010}, {44, 0.017},   {48, 0.027},
                                       {56, 0.038}, {64, 0.080}, {80, 0.40},    {96, 2.0},
                                       {112, 15.0}, {128, 50.0}, {160, 1500.0}, {200, 1.0e5}};
  const double b = std::clamp(static_cast<double>(bits), 32.0, 200.0);
  std::size_t k = 0;
  while (k + 2 < std::size(measured) && measured[k + 1].bits < b) ++k;
  const double t = (b - measured[k].bits) / (measured[k + 1].bits - measured[k].bits);
  return std::exp(std::log(measured[k].seconds) +
                  t * (std::log(measured[k + 1].seconds) - std::log(measured[k].seconds)));
}

double rho_expected_seconds(const BigInt& q, long p_bits) {
  const double step = p_bits <= 64 ? 1.8e-9 : 6.0e-8;
  return 1.5 * std::exp2(0.5 * NTL::log(q) / std::log(2.0)) * step;
}

BigInt checked_dlog(const Group& group, const BigInt& g, const BigInt& x, DlogMethod method,
                    DlogMethod part_method, const DlogOptions& options, OpCounter& ops,
                    DlogMethod& used) {
  group.check_element(g, "dlog", "g");
  group.check_element(x, "dlog", "x");
  const Factorization order_factorization = group.element_order_factorization(g);
  const BigInt n = product(order_factorization);
  if (group.pow(x, n) != 1) {
    throw std::domain_error(
        fmt::format("dlog: x = {} is not a power of g = {} (order {}) mod p = {}", to_string(x),
                    to_string(g), to_string(n), to_string(group.p())));
  }
  used = method == DlogMethod::automatic || method == DlogMethod::index_calculus
             ? DlogMethod::pohlig_hellman
             : method;
  KnownParts known(less_big);
  const bool ph_like = method == DlogMethod::automatic || method == DlogMethod::pohlig_hellman ||
                       method == DlogMethod::index_calculus;
  const long p_bits = NTL::NumBits(group.p());
  if (options.table != nullptr && ph_like) {
    if (options.table->p() != group.p() || options.table->g() != g) {
      throw std::invalid_argument(
          fmt::format("dlog: the precomputation is for p = {}, g = {}, not p = {}, g = {}",
                      to_string(options.table->p()), to_string(options.table->g()),
                      to_string(group.p()), to_string(g)));
    }
  } else if (method == DlogMethod::index_calculus && (p_bits <= 16 || p_bits > 200)) {
    throw std::domain_error(
        fmt::format("dlog: index calculus needs 2^16 < p < 2^200; p = {} has {} bits (use auto)",
                    to_string(group.p()), p_bits));
  }
  std::optional<IndexCalculusTable> built;
  const IndexCalculusTable* table = ph_like ? options.table : nullptr;
  if (table == nullptr && ph_like && p_bits > 16 && p_bits <= 200) {
    // Index calculus covers every prime part it is asked for in one table; auto asks
    // when the largest exponent-1 part costs rho more than a whole index calculus.
    long min_part_bits = 0;
    if (method == DlogMethod::index_calculus) {
      min_part_bits = 10;
    } else if (method == DlogMethod::automatic) {
      for (const PrimePower& pp : order_factorization) {
        if (pp.exponent == 1 && pp.prime > 2 &&
            rho_expected_seconds(pp.prime, p_bits) > index_calculus_expected_seconds(p_bits)) {
          min_part_bits = 24;
        }
      }
    }
    bool any_part = false;
    for (const PrimePower& pp : order_factorization) {
      any_part |= min_part_bits > 0 && pp.exponent == 1 && pp.prime > 2 &&
                  NTL::NumBits(pp.prime) >= min_part_bits;
    }
    if (any_part) {
      IndexCalculusOptions ic;
      ic.threads = options.threads;
      ic.seed = options.seed;
      ic.min_part_bits = min_part_bits;
      ic.progress = options.progress;
      built = IndexCalculusTable::build(group, g, ic, &ops);
      table = &*built;
    }
  }
  if (table != nullptr) {
    const std::vector<BigInt> logs = table->part_logs(x, derive_seed(options.seed, 1), &ops);
    for (std::size_t k = 0; k < logs.size(); ++k) known.emplace(table->parts()[k], logs[k]);
    used = DlogMethod::index_calculus;
  }
  BigInt y;
  const auto p_word = group.p_u64();
  if (p_word && *p_word > 2) {
    y = solve(MontArith(*p_word), g, x, order_factorization, method, part_method, known,
              options.seed, ops);
  } else {
    y = solve(BigArith(group.p()), g, x, order_factorization, method, part_method, known,
              options.seed, ops);
  }
  if (group.pow(g, y) != x) {
    throw std::logic_error(fmt::format("dlog: internal error, {}^{} != {} mod {}", to_string(g),
                                       to_string(y), to_string(x), to_string(group.p())));
  }
  return y;
}

}  // namespace

double expected_dlog_work(const Group& group, const BigInt& g, const DlogOptions& options) {
  group.check_element(g, "dlog", "g");
  const Factorization parts = group.element_order_factorization(g);
  const long p_bits = NTL::NumBits(group.p());
  const double step_seconds = p_bits <= 64 ? 1.8e-9 : 6.0e-8;
  const auto root = [](const BigInt& q) { return std::exp2(0.5 * NTL::log(q) / std::log(2.0)); };
  const DlogMethod method = options.method;
  if (method == DlogMethod::bsgs || method == DlogMethod::rho) {
    const double n = root(product(parts));
    return (method == DlogMethod::bsgs ? 2.0 : 1.5) * n;
  }
  // Pohlig–Hellman like: which parts index calculus takes (as checked_dlog decides).
  const bool ic_range = p_bits > 16 && p_bits <= 200;
  long min_part_bits = 0;
  if (method == DlogMethod::index_calculus) {
    min_part_bits = 10;
  } else if (method == DlogMethod::automatic && ic_range) {
    for (const PrimePower& pp : parts) {
      if (pp.exponent == 1 && pp.prime > 2 &&
          rho_expected_seconds(pp.prime, p_bits) > index_calculus_expected_seconds(p_bits))
        min_part_bits = 24;
    }
  }
  double work = 0.0;
  bool any_ic = false;
  for (const PrimePower& pp : parts) {
    // A table covers its parts with a descent (cheap next to a precomputation).
    const bool by_table = options.table != nullptr &&
                          std::find(options.table->parts().begin(), options.table->parts().end(),
                                    pp.prime) != options.table->parts().end();
    const bool by_ic = by_table || (min_part_bits > 0 && ic_range && pp.exponent == 1 &&
                                    pp.prime > 2 && NTL::NumBits(pp.prime) >= min_part_bits);
    if (by_ic) {
      any_ic = true;
      continue;
    }
    const double per_power =
        NTL::NumBits(pp.prime) < 36 ? 2.0 * root(pp.prime) : 1.5 * root(pp.prime);
    work += static_cast<double>(pp.exponent) * per_power;
  }
  if (any_ic && options.table == nullptr)
    work += index_calculus_expected_seconds(p_bits) / step_seconds;
  return work;
}

std::string_view to_string(DlogMethod method) {
  switch (method) {
    case DlogMethod::automatic:
      return "auto";
    case DlogMethod::bsgs:
      return "bsgs";
    case DlogMethod::rho:
      return "rho";
    case DlogMethod::pohlig_hellman:
      return "pohlig-hellman";
    case DlogMethod::index_calculus:
      return "index-calculus";
  }
  return "unknown";
}

DlogMethod parse_dlog_method(std::string_view text) {
  for (DlogMethod m : {DlogMethod::automatic, DlogMethod::bsgs, DlogMethod::rho,
                       DlogMethod::pohlig_hellman, DlogMethod::index_calculus}) {
    if (text == to_string(m)) return m;
  }
  throw std::invalid_argument(
      fmt::format("method '{}' is not one of auto, bsgs, rho, pohlig-hellman, index-calculus",
                  std::string(text)));
}

DlogResult solve_dlog(const Group& group, const BigInt& g, const BigInt& x,
                      const DlogOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  OpCounter meter(options.budget.value_or(std::numeric_limits<std::uint64_t>::max()));
  DlogResult result;
  try {
    result.y = checked_dlog(group, g, x, options.method, DlogMethod::automatic, options, meter,
                            result.method_used);
  } catch (const BudgetExhausted&) {
    result.y.reset();
  }
  result.work = meter.used();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

BigInt dlog(const Group& group, const BigInt& g, const BigInt& x, DlogMethod method,
            std::uint64_t seed) {
  DlogOptions options;
  options.method = method;
  options.seed = seed;
  return *solve_dlog(group, g, x, options).y;
}

BigInt dlog_pohlig_hellman(const Group& group, const BigInt& g, const BigInt& x,
                           DlogMethod part_method, std::uint64_t seed) {
  if (part_method == DlogMethod::pohlig_hellman || part_method == DlogMethod::index_calculus) {
    throw std::invalid_argument("dlog_pohlig_hellman: part method must be auto, bsgs or rho");
  }
  OpCounter unlimited;
  DlogOptions options;
  options.seed = seed;
  DlogMethod used{};
  return checked_dlog(group, g, x, DlogMethod::pohlig_hellman, part_method, options, unlimited,
                      used);
}

std::optional<BigInt> dlog_with_budget(const Group& group, const BigInt& g, const BigInt& x,
                                       std::uint64_t max_group_operations, std::uint64_t seed) {
  DlogOptions options;
  options.seed = seed;
  options.budget = max_group_operations;
  return solve_dlog(group, g, x, options).y;
}

}  // namespace pqrl::dlp
