#include "pqrl/dlp/group.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

#include "pqrl/dlp/montgomery.hpp"
#include "pqrl/dlp/primality.hpp"

namespace pqrl::dlp {

namespace {

BigInt validated_prime(BigInt p, const char* who) {
  if (!is_prime(p))
    throw std::domain_error(fmt::format("{}: p = {} is not prime", who, to_string(p)));
  return p;
}

}  // namespace

Group::Group(BigInt p) : p_(validated_prime(std::move(p), "group")) {
  factorization_ = factor(p_ - 1);
  if (NTL::NumBits(p_) <= 64) p_u64_ = to_u64(p_);
}

Group::Group(BigInt p, Factorization p_minus_1)
    : p_(validated_prime(std::move(p), "group")), factorization_(std::move(p_minus_1)) {
  check_factorization(p_ - 1, factorization_,
                      fmt::format("group: the factorization of p - 1 for p = {}", to_string(p_)));
  if (NTL::NumBits(p_) <= 64) p_u64_ = to_u64(p_);
}

void Group::check_element(const BigInt& x, const char* who, const char* what) const {
  if (x < 1 || x >= p_) {
    throw std::domain_error(fmt::format("{}: {} = {} outside [1, p-1] (p = {})", who, what,
                                        to_string(x), to_string(p_)));
  }
}

BigInt Group::mul(const BigInt& a, const BigInt& b) const { return NTL::MulMod(a, b, p_); }

BigInt Group::pow(const BigInt& base, const BigInt& exponent) const {
  BigInt b = base % p_;  // NTL's % is in [0, p)
  if (exponent < 0) {
    if (NTL::IsZero(b)) {
      throw std::domain_error(fmt::format("group: base {} is not invertible mod p = {}",
                                          to_string(base), to_string(p_)));
    }
    b = NTL::InvMod(b, p_);
    return pow(b, -exponent);
  }
  if (p_u64_ && *p_u64_ > 2 && NTL::NumBits(exponent) <= 64) {
    return from_u64(detail::pow_mod_u64(to_u64(b), to_u64(exponent), *p_u64_));
  }
  return NTL::PowerMod(b, exponent, p_);
}

bool Group::is_generator(const BigInt& g) const {
  check_element(g, "group", "g");
  const BigInt n = order();
  for (const PrimePower& pp : factorization_) {
    if (pow(g, n / pp.prime) == 1) return false;
  }
  return true;
}

BigInt Group::smallest_generator() const {
  for (BigInt g(1); g < p_; ++g) {
    if (is_generator(g)) return g;
  }
  // Z_p^* is cyclic, so the loop always returns.
  throw std::logic_error(fmt::format("group: none found for p = {}", to_string(p_)));
}

BigInt Group::random_generator(Rng& rng) const {
  while (true) {
    BigInt g = random_below(rng, order()) + 1;
    if (is_generator(g)) return g;
  }
}

Factorization Group::element_order_factorization(const BigInt& x) const {
  check_element(x, "group", "x");
  Factorization result;
  const BigInt n = order();
  for (const PrimePower& pp : factorization_) {
    // The q-part of ord(x): raise x to the q-free part of n, then count q-powers to 1.
    BigInt q_power = NTL::power(pp.prime, pp.exponent);
    BigInt y = pow(x, n / q_power);
    long e = 0;
    while (y != 1) {
      y = pow(y, pp.prime);
      ++e;
    }
    if (e > 0) result.push_back({pp.prime, e});
  }
  return result;
}

BigInt Group::element_order(const BigInt& x) const {
  return product(element_order_factorization(x));
}

}  // namespace pqrl::dlp
