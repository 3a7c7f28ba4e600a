#include "pqrl/dlp/primality.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "pqrl/dlp/montgomery.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::is_prime;
using pqrl::dlp::is_prime_u64;
using pqrl::dlp::is_strong_lucas_probable_prime;
using pqrl::dlp::is_strong_probable_prime;
using pqrl::dlp::parse_bigint;
using pqrl::dlp::testing::brute_is_prime;

BigInt big(const char* text) { return parse_bigint(text); }

TEST(Primality, AgreesWithTrialDivisionBelow200000) {
  for (std::uint64_t n = 0; n < 200000; ++n) {
    ASSERT_EQ(is_prime(pqrl::dlp::from_u64(n)), brute_is_prime(n)) << n;
    ASSERT_EQ(is_prime_u64(n), brute_is_prime(n)) << n;
  }
}

TEST(Primality, NegativeNumbersAreNotPrime) {
  EXPECT_FALSE(is_prime(BigInt(-7)));
  EXPECT_FALSE(is_prime(BigInt(-2)));
}

TEST(Primality, KnownPrimes) {
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(61) - 1));    // Mersenne M61
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(127) - 1));   // Mersenne M127
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(64) - 59));   // largest prime below 2^64
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(89) - 1));    // Mersenne M89
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(521) - 1));   // Mersenne M521
  EXPECT_TRUE(is_prime(NTL::power2_ZZ(255) - 19));  // the Curve25519 field prime
  EXPECT_TRUE(is_prime(big("1000000007")));
  EXPECT_TRUE(is_prime(big("18446744073709551557")));  // = 2^64 − 59, decimal
  EXPECT_TRUE(is_prime_u64(18446744073709551557ULL));
  // Neighbours of the primes above are composite.
  EXPECT_FALSE(is_prime(NTL::power2_ZZ(64) - 57));
  EXPECT_FALSE(is_prime(NTL::power2_ZZ(127) + 1));
  EXPECT_FALSE(is_prime(NTL::power2_ZZ(67) - 1));  // 193707721 · 761838257287 (Cole 1903)
  EXPECT_EQ(BigInt(193707721) * BigInt(761838257287L), NTL::power2_ZZ(67) - 1);
}

// Korselt's criterion: n squarefree composite and (q − 1) | (n − 1) for every prime q | n.
bool is_carmichael_by_korselt(const std::vector<long>& primes, const BigInt& n) {
  BigInt product(1);
  for (long q : primes) {
    product *= q;
    if (!NTL::IsZero((n - 1) % BigInt(q - 1))) return false;
  }
  return product == n && primes.size() >= 3;
}

TEST(Primality, RejectsCarmichaelNumbers) {
  // The first Carmichael numbers (OEIS A002997) with their factorizations.
  const std::vector<std::pair<long, std::vector<long>>> carmichael = {
      {561, {3, 11, 17}},         {1105, {5, 13, 17}},        {1729, {7, 13, 19}},
      {2465, {5, 17, 29}},        {2821, {7, 13, 31}},        {6601, {7, 23, 41}},
      {8911, {7, 19, 67}},        {10585, {5, 29, 73}},       {15841, {7, 31, 73}},
      {29341, {13, 37, 61}},      {41041, {7, 11, 13, 41}},   {46657, {13, 37, 97}},
      {52633, {7, 73, 103}},      {62745, {3, 5, 47, 89}},    {63973, {7, 13, 19, 37}},
      {75361, {11, 13, 17, 31}},  {101101, {7, 11, 13, 101}}, {115921, {13, 37, 241}},
      {126217, {7, 13, 19, 73}},  {162401, {17, 41, 233}},    {172081, {7, 13, 31, 61}},
      {188461, {7, 13, 19, 109}}, {252601, {41, 61, 101}},    {278545, {5, 17, 29, 113}},
  };
  for (const auto& [n, primes] : carmichael) {
    ASSERT_TRUE(is_carmichael_by_korselt(primes, BigInt(n))) << n;
    EXPECT_FALSE(is_prime(BigInt(n))) << n;
  }
}

TEST(Primality, RejectsLargeChernickCarmichaelNumbers) {
  // Chernick: (6k+1)(12k+1)(18k+1) is a Carmichael number when all three factors
  // are prime. Take the first few above 2^64, where is_prime runs BPSW.
  int found = 0;
  for (long k = 1L << 20; found < 5; ++k) {
    const std::vector<long> f{6 * k + 1, 12 * k + 1, 18 * k + 1};
    if (!brute_is_prime(f[0]) || !brute_is_prime(f[1]) || !brute_is_prime(f[2])) continue;
    const BigInt n = BigInt(f[0]) * f[1] * f[2];
    if (NTL::NumBits(n) <= 64) continue;
    ASSERT_TRUE(is_carmichael_by_korselt(f, n));
    EXPECT_FALSE(is_prime(n)) << n;
    ++found;
  }
}

TEST(Primality, RejectsStrongPseudoprimesToTheFirstPrimeBases) {
  // ψ_9..ψ_13: the least strong pseudoprimes to all prime bases up to 23, 37 and 41
  // (Jaeschke; Sorenson & Webster), with their published factorizations.
  struct Case {
    const char* n;
    std::vector<long> factors;
    long last_base;
  };
  const Case cases[] = {
      {"3825123056546413051", {149491, 747451, 34233211}, 23},
      {"318665857834031151167461", {399165290221, 798330580441}, 37},
      {"3317044064679887385961981", {1287836182261, 2575672364521}, 41},
  };
  for (const Case& c : cases) {
    const BigInt n = big(c.n);
    BigInt product(1);
    for (long f : c.factors) product *= f;
    EXPECT_EQ(product, n) << c.n;
    // They really fool Miller–Rabin with every prime base up to last_base ...
    for (long base : {2L, 3L, 5L, 7L, 11L, 13L, 17L, 19L, 23L, 29L, 31L, 37L, 41L}) {
      if (base > c.last_base) break;
      EXPECT_TRUE(is_strong_probable_prime(n, BigInt(base))) << c.n << " base " << base;
    }
    // ... and still are not prime for us.
    EXPECT_FALSE(is_prime(n)) << c.n;
  }
  EXPECT_FALSE(is_prime_u64(3825123056546413051ULL));
}

TEST(Primality, StrongBase2PseudoprimesAreCaughtByLucasAndViceVersa) {
  // Strong pseudoprimes to base 2 (OEIS A001262) pass half of BPSW ...
  for (long n : {2047L, 3277L, 4033L, 4681L, 8321L, 15841L, 29341L, 42799L, 49141L, 52633L}) {
    EXPECT_TRUE(is_strong_probable_prime(BigInt(n), BigInt(2))) << n;
    EXPECT_FALSE(is_strong_lucas_probable_prime(BigInt(n))) << n;
    EXPECT_FALSE(is_prime(BigInt(n))) << n;
  }
  // ... and strong Lucas pseudoprimes (Selfridge parameters, OEIS A217255) pass the other half.
  for (long n : {5459L, 5777L, 10877L, 16109L, 18971L, 22499L, 24569L, 25199L, 40309L, 58519L}) {
    EXPECT_TRUE(is_strong_lucas_probable_prime(BigInt(n))) << n;
    EXPECT_FALSE(is_strong_probable_prime(BigInt(n), BigInt(2))) << n;
    EXPECT_FALSE(is_prime(BigInt(n))) << n;
  }
}

TEST(Primality, LucasTestAcceptsPrimesAndRejectsSquares) {
  for (std::uint64_t n = 3; n < 20000; n += 2) {
    const BigInt nb = pqrl::dlp::from_u64(n);
    if (brute_is_prime(n)) {
      ASSERT_TRUE(is_strong_lucas_probable_prime(nb)) << n;
    }
  }
  EXPECT_FALSE(is_strong_lucas_probable_prime(BigInt(9)));
  EXPECT_FALSE(is_strong_lucas_probable_prime(BigInt(1046529)));  // 1023^2
  EXPECT_FALSE(is_prime(NTL::sqr(NTL::power2_ZZ(61) - 1)));
}

TEST(Primality, AgreesWithNtlOnRandomLargeNumbers) {
  pqrl::Rng rng(2021);
  int primes = 0;
  for (int i = 0; i < 1500; ++i) {
    const long bits = 65 + static_cast<long>(pqrl::uniform_below(rng, 200));
    BigInt n = pqrl::dlp::random_bits_exact(rng, bits);
    NTL::SetBit(n, 0);
    const bool ours = is_prime(n);
    EXPECT_EQ(ours, NTL::ProbPrime(n, 40) != 0) << n;
    primes += ours;
  }
  EXPECT_GT(primes, 10);  // the sample contains primes, so both answers were exercised
  // Products of two primes above 2^32 are composite with no small factor.
  for (int i = 0; i < 50; ++i) {
    BigInt a = NTL::NextPrime(pqrl::dlp::random_bits_exact(rng, 40));
    BigInt b = NTL::NextPrime(pqrl::dlp::random_bits_exact(rng, 60));
    EXPECT_FALSE(is_prime(a * b));
  }
}

TEST(Primality, SixtyFourBitAgreesWithNtl) {
  pqrl::Rng rng(7);
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t n = rng() | 1U;
    ASSERT_EQ(is_prime_u64(n), NTL::ProbPrime(pqrl::dlp::from_u64(n), 40) != 0) << n;
  }
}

TEST(Primality, BadArgumentsOfTheExposedHalvesAreDomainErrors) {
  EXPECT_THAT(
      [] { is_strong_probable_prime(BigInt(10), BigInt(2)); },
      ::testing::ThrowsMessage<std::domain_error>(::testing::HasSubstr("n = 10 must be odd")));
  EXPECT_THAT([] { is_strong_probable_prime(BigInt(11), BigInt(10)); },
              ::testing::ThrowsMessage<std::domain_error>(
                  ::testing::HasSubstr("base 10 outside [2, n-2]")));
  EXPECT_THAT([] { is_strong_lucas_probable_prime(BigInt(2)); },
              ::testing::ThrowsMessage<std::domain_error>(
                  ::testing::HasSubstr("n = 2 must be odd and > 2")));
}

TEST(Montgomery, MultiplicationMatches128BitProducts) {
  pqrl::Rng rng(11);
  const std::uint64_t moduli[] = {3,
                                  5,
                                  1000000007,
                                  (1ULL << 63) - 25,
                                  (1ULL << 63) + 29,
                                  18446744073709551557ULL,
                                  ~std::uint64_t{0}};
  for (std::uint64_t n : moduli) {
    const pqrl::dlp::detail::Montgomery mont(n);
    for (int i = 0; i < 2000; ++i) {
      const std::uint64_t a = rng() % n;
      const std::uint64_t b = rng() % n;
      const std::uint64_t expected = pqrl::dlp::detail::mul_mod_u64(a, b, n);
      ASSERT_EQ(mont.from_mont(mont.mul(mont.to_mont(a), mont.to_mont(b))), expected) << n;
      const std::uint64_t e = rng();
      ASSERT_EQ(mont.from_mont(mont.pow(mont.to_mont(a), e)),
                pqrl::dlp::detail::pow_mod_u64(a, e, n));
    }
  }
}

}  // namespace
