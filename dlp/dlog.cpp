#include "dlp/dlog.hpp"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "dlp/int128.hpp"
#include "dlp/montgomery.hpp"

namespace pqrl::dlp {

namespace {

// Thrown inside the solvers when the budget of group operations is spent;
// caught by dlog_with_budget only.
struct BudgetExhausted {};

// Counts group operations against a limit (unlimited for dlog()).
class OpCounter {
 public:
  explicit OpCounter(std::uint64_t limit) : limit_(limit) {}
  void spend(std::uint64_t ops) {
    used_ += ops;
    if (used_ > limit_) throw BudgetExhausted{};
  }
  // Operations left before the limit (the rho loop checks this inline).
  std::uint64_t remaining() const { return limit_ - used_; }

 private:
  std::uint64_t limit_;
  std::uint64_t used_ = 0;
};

constexpr std::uint64_t hash_multiplier = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t bsgs_max_order_bits = 44;     // ⌈√n⌉ ≤ 2^22 table entries
constexpr std::uint64_t ph_bsgs_prime_bits = 36;      // prime parts below 2^36 go to BSGS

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
  static std::uint64_t key(const Elem& a) { return static_cast<std::uint64_t>(NTL::trunc_long(a, 64)); }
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
typename Arith::Elem counted_pow(const Arith& ar, const typename Arith::Elem& a, const E& e, OpCounter& ops) {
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
    for (std::uint64_t slot = (key * hash_multiplier) >> shift_; values_[slot] != 0; slot = (slot + 1) & mask_) {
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
std::uint64_t bsgs(const Arith& ar, const typename Arith::Elem& gamma, const typename Arith::Elem& h,
                   std::uint64_t n, OpCounter& ops) {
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
      const std::uint64_t candidate = static_cast<std::uint64_t>((static_cast<uint128>(i) * m + j) % n);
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
  throw std::logic_error("pqrl::dlp::dlog: baby-step giant-step found no log of an element of <g>");
}

// ---------------------------------------------------------------------------
// Pollard rho in <gamma> of order n: Teske's r-adding walk with r = 32 (close to a
// random walk, one multiplication and two exponent additions per step) and
// distinguished points (about one in 2^k), so a collision is detected about 2^k
// steps after it happens, with only ~√n/2^k points stored. The walk never ends
// without an answer: a useless collision (equal b) or a walk caught in a cycle
// without distinguished points restarts from a fresh random point.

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

template <class Arith, class E>
E rho(const Arith& ar, const typename Arith::Elem& gamma, const typename Arith::Elem& h, const E& n, Rng& rng,
      OpCounter& ops) {
  using Elem = typename Arith::Elem;
  // Tiny groups: exhaustive search is cheaper than setting up a walk.
  if (exponent_bits(n) <= 6) {
    Elem cur = ar.one();
    for (E k = E(0); k < n; ++k) {
      if (cur == h) return k;
      cur = ar.mul(cur, gamma);
      ops.spend(1);
    }
    throw std::logic_error("pqrl::dlp::dlog: exhaustive search found no log of an element of <g>");
  }
  constexpr int r = 32;
  const int dp_bits = static_cast<int>(exponent_bits(n) / 4);
  const std::uint64_t dp_mask = (std::uint64_t{1} << dp_bits) - 1;
  const std::uint64_t max_without_dp = std::uint64_t{32} << dp_bits;
  std::array<Elem, r> multiplier;
  std::array<E, r> mul_a;
  std::array<E, r> mul_b;
  for (int k = 0; k < r; ++k) {
    mul_a[k] = random_exponent(rng, n);
    mul_b[k] = random_exponent(rng, n);
    multiplier[k] = ar.mul(counted_pow(ar, gamma, mul_a[k], ops), counted_pow(ar, h, mul_b[k], ops));
  }
  struct Point {
    Elem x;
    E a;
    E b;
  };
  std::unordered_map<std::uint64_t, Point> distinguished;
  const BigInt n_big = to_big_exponent(n);
  while (true) {
    // A fresh walk from gamma^a h^b.
    E a = random_exponent(rng, n);
    E b = random_exponent(rng, n);
    Elem x = ar.mul(counted_pow(ar, gamma, a, ops), counted_pow(ar, h, b, ops));
    std::uint64_t since_dp = 0;
    bool restart = false;
    while (!restart) {
      // Inner loop: step until a distinguished point, charging the budget in blocks.
      // One step more than the budget allows, so running out is detected by spend().
      const std::uint64_t remaining = ops.remaining();
      const std::uint64_t allowed = remaining == std::numeric_limits<std::uint64_t>::max() ? remaining : remaining + 1;
      const std::uint64_t block = std::min<std::uint64_t>(max_without_dp - since_dp, allowed);
      std::uint64_t steps = 0;
      std::uint64_t hv = walk_hash(Arith::key(x));
      do {
        const int k = static_cast<int>(hv >> 59);
        x = ar.mul(x, multiplier[k]);
        add_mod(a, mul_a[k], n);
        add_mod(b, mul_b[k], n);
        hv = walk_hash(Arith::key(x));
        ++steps;
      } while ((hv & dp_mask) != 0 && steps < block);
      ops.spend(steps);
      since_dp += steps;
      if ((hv & dp_mask) != 0) {
        restart = true;  // cycling without distinguished points: start afresh
        break;
      }
      since_dp = 0;
      auto [it, inserted] = distinguished.try_emplace(Arith::key(x), Point{x, a, b});
      if (inserted) continue;
      if (!(it->second.x == x)) continue;  // a hash clash of two distinct elements (generic path only)
      // x = gamma^a h^b = gamma^a' h^b', so (b − b')·log h ≡ a' − a (mod n).
      const Point& other = it->second;
      if (!(other.b == b)) {
        const BigInt db = (to_big_exponent(b) - to_big_exponent(other.b)) % n_big;
        const BigInt da = (to_big_exponent(other.a) - to_big_exponent(a)) % n_big;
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
      restart = true;  // a useless collision: the same point with the same b
    }
  }
}

// ---------------------------------------------------------------------------
// Pohlig–Hellman over the factorization of n = ord(g).

template <class Arith>
BigInt prime_order_log(const Arith& ar, const typename Arith::Elem& gamma, const typename Arith::Elem& h,
                       const BigInt& q, DlogMethod method, Rng& rng, OpCounter& ops) {
  if (h == ar.one()) return BigInt(0);
  const bool use_bsgs =
      method == DlogMethod::bsgs || (method != DlogMethod::rho && NTL::NumBits(q) <= static_cast<long>(ph_bsgs_prime_bits));
  if (use_bsgs) return from_u64(bsgs(ar, gamma, h, to_u64(q), ops));
  if (NTL::NumBits(q) <= 64) return from_u64(rho(ar, gamma, h, to_u64(q), rng, ops));
  return rho(ar, gamma, h, q, rng, ops);
}

template <class Arith>
BigInt pohlig_hellman(const Arith& ar, const typename Arith::Elem& g, const typename Arith::Elem& x,
                      const Factorization& order_factorization, Rng& rng, OpCounter& ops) {
  using Elem = typename Arith::Elem;
  const BigInt n = product(order_factorization);
  BigInt y(0);
  BigInt modulus(1);
  for (const PrimePower& pp : order_factorization) {
    const BigInt& q = pp.prime;
    const BigInt qe = NTL::power(q, pp.exponent);
    const Elem g_q = counted_pow(ar, g, n / qe, ops);  // order q^e
    const Elem x_q = counted_pow(ar, x, n / qe, ops);
    const Elem gamma = counted_pow(ar, g_q, qe / q, ops);  // order q
    // Digits of log_{g_q} x_q in base q, lowest first.
    BigInt digits_value(0);
    BigInt q_k(1);
    for (long k = 0; k < pp.exponent; ++k) {
      const Elem shifted = ar.mul(x_q, counted_pow(ar, g_q, (qe - digits_value) % qe, ops));
      const Elem h_k = counted_pow(ar, shifted, qe / (q_k * q), ops);
      const BigInt d = prime_order_log(ar, gamma, h_k, q, DlogMethod::automatic, rng, ops);
      digits_value += d * q_k;
      q_k *= q;
    }
    // CRT: y ≡ digits_value (mod q^e) and the previous y (mod `modulus`).
    const BigInt t = NTL::MulMod((digits_value - y) % qe, NTL::InvMod(modulus % qe, qe), qe);
    y += modulus * t;
    modulus *= qe;
  }
  return y % n;
}

template <class Arith>
BigInt solve(const Arith& ar, const BigInt& g, const BigInt& x, const Factorization& order_factorization,
             DlogMethod method, std::uint64_t seed, OpCounter& ops) {
  Rng rng(seed);
  const auto ge = ar.from_big(g);
  const auto xe = ar.from_big(x);
  const BigInt n = product(order_factorization);
  switch (method) {
    case DlogMethod::bsgs:
      if (NTL::NumBits(n) > static_cast<long>(bsgs_max_order_bits)) {
        throw std::domain_error(fmt::format(
            "pqrl::dlp::dlog: baby-step giant-step on the order {} of g needs more than 2^22 table entries "
            "(order limit 2^44); use rho or pohlig-hellman",
            to_string(n)));
      }
      return from_u64(bsgs(ar, ge, xe, to_u64(n), ops));
    case DlogMethod::rho:
      if (NTL::NumBits(n) <= 64) return from_u64(rho(ar, ge, xe, to_u64(n), rng, ops));
      return rho(ar, ge, xe, n, rng, ops);
    case DlogMethod::automatic:
    case DlogMethod::pohlig_hellman:
      return pohlig_hellman(ar, ge, xe, order_factorization, rng, ops);
  }
  throw std::invalid_argument("pqrl::dlp::dlog: unknown method");
}

BigInt checked_dlog(const Group& group, const BigInt& g, const BigInt& x, DlogMethod method, std::uint64_t seed,
                    OpCounter& ops) {
  group.check_element(g, "pqrl::dlp::dlog", "g");
  group.check_element(x, "pqrl::dlp::dlog", "x");
  const Factorization order_factorization = group.element_order_factorization(g);
  const BigInt n = product(order_factorization);
  if (group.pow(x, n) != 1) {
    throw std::domain_error(fmt::format("pqrl::dlp::dlog: x = {} is not a power of g = {} (order {}) mod p = {}",
                                        to_string(x), to_string(g), to_string(n), to_string(group.p())));
  }
  BigInt y;
  const auto p_word = group.p_u64();
  if (p_word && *p_word > 2) {
    y = solve(MontArith(*p_word), g, x, order_factorization, method, seed, ops);
  } else {
    y = solve(BigArith(group.p()), g, x, order_factorization, method, seed, ops);
  }
  if (group.pow(g, y) != x) {
    throw std::logic_error(fmt::format("pqrl::dlp::dlog: internal error, {}^{} != {} mod {}", to_string(g),
                                       to_string(y), to_string(x), to_string(group.p())));
  }
  return y;
}

}  // namespace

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
  }
  return "unknown";
}

DlogMethod parse_dlog_method(std::string_view text) {
  for (DlogMethod m : {DlogMethod::automatic, DlogMethod::bsgs, DlogMethod::rho, DlogMethod::pohlig_hellman}) {
    if (text == to_string(m)) return m;
  }
  throw std::invalid_argument(fmt::format(
      "pqrl::dlp::parse_dlog_method: method '{}' is not one of auto, bsgs, rho, pohlig-hellman", std::string(text)));
}

BigInt dlog(const Group& group, const BigInt& g, const BigInt& x, DlogMethod method, std::uint64_t seed) {
  OpCounter unlimited(std::numeric_limits<std::uint64_t>::max());
  return checked_dlog(group, g, x, method, seed, unlimited);
}

std::optional<BigInt> dlog_with_budget(const Group& group, const BigInt& g, const BigInt& x,
                                       std::uint64_t max_group_operations, std::uint64_t seed) {
  OpCounter budget(max_group_operations);
  try {
    return checked_dlog(group, g, x, DlogMethod::automatic, seed, budget);
  } catch (const BudgetExhausted&) {
    return std::nullopt;
  }
}

}  // namespace pqrl::dlp
