#include "pqrl/dlp/concept.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "pqrl/dlp/primes.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::Concept;
using pqrl::dlp::from_u64;
using pqrl::dlp::Group;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Concept, EveryLabelOfSmallPrimesMatchesTheDefinition) {
  // For each p, g the smallest generator and every s: the +1 set is exactly
  // {g^(s+i) : 0 ≤ i ≤ (p−3)/2} (by enumeration), and the labels sum to 0.
  for (const std::uint64_t p : {3ULL, 5ULL, 7ULL, 11ULL, 23ULL, 47ULL, 83ULL, 97ULL}) {
    const Group group(from_u64(p));
    const BigInt g = group.smallest_generator();
    const std::uint64_t gw = NTL::conv<long>(g);
    for (std::uint64_t s = 0; s + 1 < p; ++s) {
      const Concept f(group, g, from_u64(s));
      std::map<std::uint64_t, int> expected;
      std::uint64_t x = 1;
      for (std::uint64_t y = 0; y + 1 < p; ++y) {
        const std::uint64_t offset = (y + (p - 1) - s) % (p - 1);
        expected[x] = offset <= (p - 3) / 2 ? +1 : -1;
        x = x * gw % p;
      }
      long sum = 0;
      for (std::uint64_t e = 1; e < p; ++e) {
        const int label = f.label(from_u64(e));
        ASSERT_EQ(label, expected.at(e)) << "p = " << p << ", s = " << s << ", x = " << e;
        ASSERT_EQ(label, f.label_of_log(from_u64(*pqrl::dlp::testing::brute_log(gw, e, p))));
        sum += label;
      }
      ASSERT_EQ(sum, 0) << "p = " << p << ", s = " << s;
    }
  }
}

TEST(Concept, LabelOfLogWrapsAroundModuloPMinusOne) {
  const Concept f(Group(BigInt(11)), BigInt(2), BigInt(8));  // +1 for logs 8, 9, 0, 1, 2
  const int expected[10] = {+1, +1, +1, -1, -1, -1, -1, -1, +1, +1};
  for (long y = 0; y < 10; ++y) {
    EXPECT_EQ(f.label_of_log(BigInt(y)), expected[y]) << y;
    EXPECT_EQ(f.label_of_log(BigInt(y + 10)), expected[y]);  // taken mod p − 1
    EXPECT_EQ(f.label_of_log(BigInt(y - 30)), expected[y]);
  }
}

TEST(Concept, SamplerDrawsUniformLogsWithConsistentLabels) {
  const Group group(BigInt(11));
  const Concept f(group, BigInt(2), BigInt(3));
  pqrl::Rng rng(12);
  std::map<long, int> counts;
  int plus = 0;
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) {
    const auto sample = pqrl::dlp::sample_labelled_point(f, rng);
    ASSERT_EQ(sample.point.x, group.pow(BigInt(2), sample.log.y));
    ASSERT_EQ(sample.point.label, f.label(sample.point.x));
    ++counts[NTL::conv<long>(sample.log.y)];
    plus += sample.point.label > 0;
  }
  // Ten logs, 2000 expected each, σ = √(20000·0.1·0.9) ≈ 42: ±6σ.
  ASSERT_EQ(counts.size(), 10U);
  for (const auto& [y, count] : counts) EXPECT_NEAR(count, 2000, 255) << y;
  // Half the labels +1: σ = √(20000/4) ≈ 71.
  EXPECT_NEAR(plus, draws / 2, 430);
}

TEST(Concept, SamplerScalesToLargePrimesAndIsSeeded) {
  pqrl::Rng prime_rng(512);
  const auto safe = pqrl::dlp::random_safe_prime(512, prime_rng);
  const Group group(safe.p, safe.p_minus_1);
  const Concept f(group, group.smallest_generator(), (safe.p - 1) / 3);
  pqrl::Rng a(1), b(1);
  for (int i = 0; i < 20; ++i) {
    const auto sa = pqrl::dlp::sample_labelled_point(f, a);
    const auto sb = pqrl::dlp::sample_labelled_point(f, b);
    EXPECT_EQ(sa.point, sb.point);
    EXPECT_EQ(sa.log, sb.log);
    EXPECT_EQ(sa.point.x, group.pow(f.g(), sa.log.y));
    EXPECT_EQ(sa.point.label, f.label_of_log(sa.log.y));
  }
}

TEST(Concept, BadInputsNameTheValue) {
  const Group group(BigInt(11));
  EXPECT_THAT(
      [&] { Concept(group, BigInt(3), BigInt(0)); },
      ThrowsMessage<std::domain_error>(HasSubstr("g = 3 does not generate Z_p^* for p = 11")));
  EXPECT_THAT([&] { Concept(group, BigInt(0), BigInt(0)); },
              ThrowsMessage<std::domain_error>(HasSubstr("g = 0 outside [1, p-1]")));
  EXPECT_THAT([&] { Concept(group, BigInt(2), BigInt(10)); },
              ThrowsMessage<std::out_of_range>(HasSubstr("s = 10 outside [0, p-2] (p = 11)")));
  EXPECT_THAT([&] { Concept(group, BigInt(2), BigInt(-1)); },
              ThrowsMessage<std::out_of_range>(HasSubstr("s = -1 outside [0, p-2]")));
  EXPECT_THAT([] { Concept(Group(BigInt(2)), BigInt(1), BigInt(0)); },
              ThrowsMessage<std::domain_error>(HasSubstr("p = 2 must be an odd prime")));
  const Concept f(group, BigInt(2), BigInt(0));
  EXPECT_THAT([&] { f.label(BigInt(11)); },
              ThrowsMessage<std::domain_error>(HasSubstr("x = 11 outside [1, p-1]")));
}

}  // namespace
