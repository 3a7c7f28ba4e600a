#include "pqrl/dlp/factorization.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/dlp/primality.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::factor;
using pqrl::dlp::Factorization;
using pqrl::dlp::from_u64;
using pqrl::dlp::parse_bigint;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Factorization by trial division over machine words: the oracle.
Factorization brute_factor(std::uint64_t n) {
  Factorization result;
  for (std::uint64_t d = 2; d * d <= n; ++d) {
    long e = 0;
    while (n % d == 0) {
      n /= d;
      ++e;
    }
    if (e > 0) result.push_back({from_u64(d), e});
  }
  if (n > 1) result.push_back({from_u64(n), 1});
  return result;
}

TEST(Factorization, AgreesWithTrialDivisionBelow20000) {
  for (std::uint64_t n = 1; n < 20000; ++n) ASSERT_EQ(factor(from_u64(n)), brute_factor(n)) << n;
}

TEST(Factorization, SplitsSemiprimesWithRho) {
  pqrl::Rng rng(3);
  for (int i = 0; i < 30; ++i) {
    // Both factors above the trial-division bound: the 64-bit and the big rho paths.
    const long bits_a = 20 + static_cast<long>(pqrl::uniform_below(rng, 14));
    const long bits_b = 20 + static_cast<long>(pqrl::uniform_below(rng, 40));
    BigInt a = NTL::NextPrime(pqrl::dlp::random_bits_exact(rng, bits_a));
    BigInt b = NTL::NextPrime(pqrl::dlp::random_bits_exact(rng, bits_b));
    if (a == b) continue;
    if (b < a) std::swap(a, b);
    const Factorization f = factor(a * a * b);
    ASSERT_EQ(f, (Factorization{{a, 2}, {b, 1}})) << a << " * " << a << " * " << b;
  }
}

TEST(Factorization, KnownFactorizations) {
  // 2^128 − 1 = F0 F1 ... F6 (Fermat numbers; F5 = 641 · 6700417 by Euler, F6 by Landry).
  const Factorization expected{
      {BigInt(3), 1},      {BigInt(5), 1},       {BigInt(17), 1},
      {BigInt(257), 1},    {BigInt(641), 1},     {BigInt(65537), 1},
      {BigInt(274177), 1}, {BigInt(6700417), 1}, {parse_bigint("67280421310721"), 1}};
  EXPECT_EQ(factor(NTL::power2_ZZ(128) - 1), expected);
  // 2^67 − 1 = 193707721 · 761838257287 (Cole 1903).
  EXPECT_EQ(factor(NTL::power2_ZZ(67) - 1),
            (Factorization{{BigInt(193707721), 1}, {parse_bigint("761838257287"), 1}}));
  EXPECT_EQ(factor(BigInt(1)), Factorization{});
  EXPECT_EQ(factor(NTL::power2_ZZ(100)), (Factorization{{BigInt(2), 100}}));
  const BigInt m127 = NTL::power2_ZZ(127) - 1;  // prime: no splitting needed
  EXPECT_EQ(factor(m127), (Factorization{{m127, 1}}));
}

TEST(Factorization, ProductAndToString) {
  const Factorization f{{BigInt(2), 3}, {BigInt(5), 1}, {BigInt(7), 2}};
  EXPECT_EQ(pqrl::dlp::product(f), BigInt(2 * 2 * 2 * 5 * 7 * 7));
  EXPECT_EQ(pqrl::dlp::to_string(f), "2^3 * 5 * 7^2");
  EXPECT_EQ(pqrl::dlp::to_string(Factorization{}), "1");
}

TEST(Factorization, GivesUpWithAClearErrorBeyondItsBound) {
  const BigInt a = NTL::NextPrime(NTL::power2_ZZ(59));
  const BigInt b = NTL::NextPrime(NTL::power2_ZZ(61));
  const BigInt n = a * b;
  const pqrl::dlp::FactorLimits tight{1U << 10, 1000};
  EXPECT_THAT([&] { factor(n, tight); },
              ThrowsMessage<std::domain_error>(
                  AllOf(HasSubstr("cannot split the composite cofactor " + pqrl::dlp::to_string(n)),
                        HasSubstr("within 1000 Pollard-Brent iterations"),
                        HasSubstr("pass the factorization instead"))));
  EXPECT_THAT([] { factor(BigInt(0)); },
              ThrowsMessage<std::domain_error>(HasSubstr("n = 0 must be at least 1")));
  EXPECT_THAT([] { factor(BigInt(-12)); }, ThrowsMessage<std::domain_error>(HasSubstr("n = -12")));
}

TEST(Factorization, CheckFactorizationRejectsWrongOnes) {
  const std::string who = "test";
  EXPECT_NO_THROW(
      pqrl::dlp::check_factorization(BigInt(12), {{BigInt(2), 2}, {BigInt(3), 1}}, who));
  EXPECT_THAT(
      [&] {
        pqrl::dlp::check_factorization(BigInt(12), {{BigInt(2), 1}, {BigInt(3), 1}}, who);
      },
      ThrowsMessage<std::domain_error>(HasSubstr("multiplies to 6, not 12")));
  EXPECT_THAT(
      [&] {
        pqrl::dlp::check_factorization(BigInt(12), {{BigInt(4), 1}, {BigInt(3), 1}}, who);
      },
      ThrowsMessage<std::domain_error>(HasSubstr("factor 4 is not prime")));
  EXPECT_THAT(
      [&] {
        pqrl::dlp::check_factorization(BigInt(12), {{BigInt(3), 1}, {BigInt(2), 2}}, who);
      },
      ThrowsMessage<std::domain_error>(HasSubstr("not sorted")));
  EXPECT_THAT(
      [&] {
        pqrl::dlp::check_factorization(BigInt(3), {{BigInt(3), 1}, {BigInt(2), 0}}, who);
      },
      ThrowsMessage<std::domain_error>(HasSubstr("exponent 0 of prime 2")));
}

}  // namespace
