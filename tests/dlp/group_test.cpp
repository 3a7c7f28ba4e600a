#include "pqrl/dlp/group.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "pqrl/dlp/primes.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::from_u64;
using pqrl::dlp::Group;
using pqrl::dlp::parse_bigint;
using pqrl::dlp::testing::brute_order;
using pqrl::dlp::testing::primes_below;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Group, GeneratorsOfEveryPrimeBelow2000MatchBruteForce) {
  for (const std::uint64_t p : primes_below(2000)) {
    const Group group(from_u64(p));
    std::uint64_t first_generator = 0;
    std::uint64_t generators = 0;
    for (std::uint64_t g = 1; g < p; ++g) {
      // Brute force: g generates iff no power g^k with 1 ≤ k < p−1 is 1.
      bool generates = true;
      std::uint64_t y = 1;
      for (std::uint64_t k = 1; k < p - 1 && generates; ++k) {
        y = y * g % p;
        generates = y != 1;
      }
      ASSERT_EQ(group.is_generator(from_u64(g)), generates) << "p = " << p << ", g = " << g;
      if (generates && first_generator == 0) first_generator = g;
      generators += generates;
    }
    ASSERT_EQ(group.smallest_generator(), from_u64(first_generator)) << p;
    // φ(p−1) generators, φ from the group's own factorization.
    BigInt phi(1);
    for (const auto& pp : group.factorization())
      phi *= (pp.prime - 1) * NTL::power(pp.prime, pp.exponent - 1);
    ASSERT_EQ(from_u64(generators), phi) << p;
  }
}

TEST(Group, ElementOrdersBelow500MatchBruteForce) {
  for (const std::uint64_t p : primes_below(500)) {
    const Group group(from_u64(p));
    for (std::uint64_t x = 1; x < p; ++x) {
      ASSERT_EQ(group.element_order(from_u64(x)), from_u64(brute_order(x, p)))
          << "p = " << p << ", x = " << x;
    }
  }
}

TEST(Group, KnownSmallestPrimitiveRoots) {
  EXPECT_EQ(Group(BigInt(1000000007)).smallest_generator(), 5);
  EXPECT_EQ(Group(BigInt(998244353)).smallest_generator(), 3);  // 119·2^23 + 1, NTT's prime
  EXPECT_EQ(Group(NTL::power2_ZZ(61) - 1).smallest_generator(), 37);
  EXPECT_EQ(Group(BigInt(2)).smallest_generator(), 1);  // Z_2^* = {1}
  EXPECT_EQ(Group(BigInt(3)).smallest_generator(), 2);
}

TEST(Group, RandomGeneratorIsUniformOverGenerators) {
  // p = 23: φ(22) = 10 generators; 20000 draws, ~2000 each. A count outside
  // 2000 ± 6σ (σ = √(20000·0.1·0.9) ≈ 42) would mean a biased sampler.
  const Group group(BigInt(23));
  pqrl::Rng rng(4);
  std::map<long, int> counts;
  for (int i = 0; i < 20000; ++i) {
    const BigInt g = group.random_generator(rng);
    ASSERT_EQ(brute_order(NTL::conv<long>(g), 23), 22U);
    ++counts[NTL::conv<long>(g)];
  }
  EXPECT_EQ(counts.size(), 10U);
  for (const auto& [g, count] : counts) {
    EXPECT_NEAR(count, 2000, 255) << g;
  }
  pqrl::Rng a(77), b(77);
  const Group big(NTL::power2_ZZ(127) - 1);
  EXPECT_EQ(big.random_generator(a), big.random_generator(b));
}

TEST(Group, PowMatchesRepeatedMultiplication) {
  const Group group(BigInt(1009));
  for (long base = -20; base < 40; ++base) {
    long expected = 1;
    const long b = ((base % 1009) + 1009) % 1009;
    for (long e = 0; e < 50; ++e) {
      ASSERT_EQ(group.pow(BigInt(base), BigInt(e)), expected) << base << "^" << e;
      expected = expected * b % 1009;
    }
  }
  // Negative exponents invert: 3^-1 · 3 = 1.
  EXPECT_EQ(group.mul(group.pow(BigInt(3), BigInt(-1)), BigInt(3)), 1);
  EXPECT_EQ(group.pow(BigInt(5), BigInt(-7)),
            group.pow(group.pow(BigInt(5), BigInt(7)), BigInt(-1)));
  EXPECT_THAT([&] { group.pow(BigInt(1009), BigInt(-1)); },
              ThrowsMessage<std::domain_error>(HasSubstr("base 1009 is not invertible")));
  // The 64-bit fast path and NTL agree above 2^63.
  const Group wide(NTL::power2_ZZ(64) - 59);
  pqrl::Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const BigInt x = pqrl::dlp::random_below(rng, wide.p());
    const BigInt e = pqrl::dlp::random_below(rng, NTL::power2_ZZ(64));
    ASSERT_EQ(wide.pow(x, e), NTL::PowerMod(x, e, wide.p()));
  }
}

TEST(Group, AcceptsAGivenFactorizationAndChecksIt) {
  pqrl::Rng rng(6);
  const auto smooth = pqrl::dlp::random_smooth_prime(256, 1U << 20, rng);
  const Group group(smooth.p, smooth.p_minus_1);
  EXPECT_EQ(group.factorization(), smooth.p_minus_1);
  EXPECT_EQ(group.order(), smooth.p - 1);
  const BigInt g = group.smallest_generator();
  EXPECT_TRUE(group.is_generator(g));
  EXPECT_EQ(group.element_order(g), group.order());
  EXPECT_FALSE(group.p_u64().has_value());
  auto wrong = smooth.p_minus_1;
  wrong.back().exponent += 1;
  EXPECT_THAT([&] { Group(smooth.p, wrong); },
              ThrowsMessage<std::domain_error>(HasSubstr("the factorization of p - 1 for p = " +
                                                         pqrl::dlp::to_string(smooth.p))));
}

TEST(Group, BadInputsAreDomainErrorsNamingTheValue) {
  EXPECT_THAT([] { Group(BigInt(561)); },
              ThrowsMessage<std::domain_error>(HasSubstr("p = 561 is not prime")));
  EXPECT_THAT([] { Group(BigInt(1)); },
              ThrowsMessage<std::domain_error>(HasSubstr("p = 1 is not prime")));
  EXPECT_THAT([] { Group(BigInt(-7)); },
              ThrowsMessage<std::domain_error>(HasSubstr("p = -7 is not prime")));
  EXPECT_THAT(
      [] {
        Group(BigInt(15), {{BigInt(2), 1}, {BigInt(7), 1}});
      },
      ThrowsMessage<std::domain_error>(HasSubstr("p = 15 is not prime")));
  const Group group(BigInt(101));
  EXPECT_THAT([&] { group.is_generator(BigInt(0)); },
              ThrowsMessage<std::domain_error>(HasSubstr("g = 0 outside [1, p-1] (p = 101)")));
  EXPECT_THAT([&] { group.is_generator(BigInt(101)); },
              ThrowsMessage<std::domain_error>(HasSubstr("g = 101 outside [1, p-1]")));
  EXPECT_THAT([&] { group.element_order(BigInt(-3)); },
              ThrowsMessage<std::domain_error>(HasSubstr("x = -3 outside [1, p-1]")));
}

}  // namespace
