#include "pqrl/dlp/primes.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pqrl/dlp/primality.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::product;
using pqrl::dlp::random_prime;
using pqrl::dlp::random_safe_prime;
using pqrl::dlp::random_smooth_prime;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The independent check: NTL's own Miller–Rabin with 40 random bases.
bool ntl_prime(const BigInt& n) { return NTL::ProbPrime(n, 40) != 0; }

TEST(Primes, RandomPrimeHasTheRequestedBits) {
  pqrl::Rng rng(1);
  for (long bits = 2; bits <= 100; ++bits) {
    const BigInt p = random_prime(bits, rng);
    ASSERT_EQ(NTL::NumBits(p), bits);
    ASSERT_TRUE(ntl_prime(p)) << p;
  }
  for (long bits : {128L, 256L, 512L, 1024L}) {
    const BigInt p = random_prime(bits, rng);
    EXPECT_EQ(NTL::NumBits(p), bits);
    EXPECT_TRUE(ntl_prime(p)) << p;
  }
}

TEST(Primes, SameSeedSamePrime) {
  pqrl::Rng a(42), b(42), c(43);
  const BigInt pa = random_prime(256, a);
  EXPECT_EQ(pa, random_prime(256, b));
  EXPECT_NE(pa, random_prime(256, c));
  pqrl::Rng d(42), e(42);
  EXPECT_EQ(random_safe_prime(64, d).p, random_safe_prime(64, e).p);
}

void expect_safe(const pqrl::dlp::PrimeWithFactorization& r, long bits) {
  EXPECT_EQ(NTL::NumBits(r.p), bits);
  const BigInt q = (r.p - 1) / 2;
  EXPECT_TRUE(ntl_prime(r.p)) << r.p;
  EXPECT_TRUE(ntl_prime(q)) << q;
  if (q == 2) {
    EXPECT_EQ(r.p_minus_1, (pqrl::dlp::Factorization{{BigInt(2), 2}}));
  } else {
    EXPECT_EQ(r.p_minus_1, (pqrl::dlp::Factorization{{BigInt(2), 1}, {q, 1}}));
  }
}

TEST(Primes, SafePrimesAreSafeWithTheRequestedBits) {
  pqrl::Rng rng(5);
  for (long bits = 4; bits <= 72; bits += 4) expect_safe(random_safe_prime(bits, rng), bits);
  for (long bits : {127L, 128L, 256L, 512L}) expect_safe(random_safe_prime(bits, rng), bits);
}

TEST(Primes, ThreeBitSafePrimesAreFiveOrSeven) {
  pqrl::Rng rng(5);
  bool saw5 = false;
  bool saw7 = false;
  for (int i = 0; i < 40; ++i) {
    const auto r = random_safe_prime(3, rng);
    ASSERT_TRUE(r.p == 5 || r.p == 7) << r.p;
    saw5 |= r.p == 5;
    saw7 |= r.p == 7;
    EXPECT_EQ(product(r.p_minus_1), r.p - 1);
  }
  EXPECT_TRUE(saw5 && saw7);
}

TEST(Primes, NtlGlobalGeneratorPlaysNoPart) {
  NTL::SetSeed(BigInt(123456));
  pqrl::Rng a(9);
  const BigInt first = random_safe_prime(256, a).p;
  const BigInt first_any = random_prime(256, a);
  NTL::SetSeed(BigInt(987654));
  (void)NTL::RandomBits_ZZ(1000);
  pqrl::Rng b(9);
  EXPECT_EQ(random_safe_prime(256, b).p, first);
  EXPECT_EQ(random_prime(256, b), first_any);
}

TEST(Primes, SmoothPrimesHaveAKnownSmoothFactorization) {
  pqrl::Rng rng(8);
  const std::pair<long, std::uint64_t> cases[] = {{64, 1U << 20},  {128, 1U << 20}, {256, 1U << 20},
                                                  {512, 1U << 20}, {64, 1000},      {256, 1U << 30},
                                                  {23, 1U << 20},  {40, 16}};
  for (const auto& [bits, bound] : cases) {
    const auto r = random_smooth_prime(bits, bound, rng);
    EXPECT_EQ(NTL::NumBits(r.p), bits);
    EXPECT_TRUE(ntl_prime(r.p)) << r.p;
    EXPECT_EQ(product(r.p_minus_1), r.p - 1);
    for (std::size_t i = 0; i < r.p_minus_1.size(); ++i) {
      const auto& pp = r.p_minus_1[i];
      EXPECT_TRUE(ntl_prime(pp.prime)) << pp.prime;
      EXPECT_LT(pp.prime, pqrl::dlp::from_u64(bound));
      if (i > 0) {
        EXPECT_LT(r.p_minus_1[i - 1].prime, pp.prime);
      }
    }
  }
}

TEST(Primes, BadArgumentsNameTheValue) {
  pqrl::Rng rng(1);
  EXPECT_THAT([&] { random_prime(1, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("bits 1 outside [2,")));
  EXPECT_THAT([&] { random_safe_prime(2, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("bits 2 outside [3,")));
  EXPECT_THAT(
      [&] { random_smooth_prime(64, 15, rng); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("smoothness bound 15 outside [16, 2^63)")));
  EXPECT_THAT([&] { random_smooth_prime(21, 1U << 20, rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("bits 21 outside [23, 4096]")));
}

}  // namespace
