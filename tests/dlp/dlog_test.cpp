#include "pqrl/dlp/dlog.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pqrl/dlp/primality.hpp"
#include "pqrl/dlp/primes.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::dlog;
using pqrl::dlp::DlogMethod;
using pqrl::dlp::from_u64;
using pqrl::dlp::Group;
using pqrl::dlp::testing::brute_log;
using pqrl::dlp::testing::brute_order;
using pqrl::dlp::testing::primes_below;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr DlogMethod all_methods[] = {DlogMethod::automatic, DlogMethod::bsgs, DlogMethod::rho,
                                      DlogMethod::pohlig_hellman};

TEST(Dlog, EveryLogBelow500MatchesBruteForce) {
  // For each p < 500: a generator and a non-generator base (order a proper divisor),
  // every x in <g>, every method.
  for (const std::uint64_t p : primes_below(500)) {
    const Group group(from_u64(p));
    const std::uint64_t generator = NTL::conv<long>(group.smallest_generator());
    std::vector<std::uint64_t> bases{generator};
    if (p > 3) bases.push_back(generator * generator % p);  // order (p−1)/2
    for (const std::uint64_t g : bases) {
      const std::uint64_t order = brute_order(g, p);
      std::uint64_t x = 1;
      for (std::uint64_t k = 0; k < order; ++k) {
        const auto expected = brute_log(g, x, p);
        ASSERT_TRUE(expected.has_value());
        for (const DlogMethod method : all_methods) {
          if (p > 200 && method != DlogMethod::automatic) continue;  // keep the test quick
          ASSERT_EQ(dlog(group, from_u64(g), from_u64(x), method, k), from_u64(*expected))
              << "p = " << p << ", g = " << g << ", x = " << x << ", method " << to_string(method);
        }
        x = x * g % p;
      }
    }
  }
}

TEST(Dlog, RhoWalksOnSmallOrdersAlwaysAnswer) {
  // Orders 2^8..2^13, just above rho's exhaustive-search cut-off: the walks are
  // short, collisions often useless, restarts frequent. Every x, checked against a
  // table of logs built by enumeration.
  for (const std::uint64_t p : {257ULL, 1009ULL, 2003ULL, 4001ULL, 8191ULL}) {
    const Group group(from_u64(p));
    const std::uint64_t g = NTL::conv<long>(group.smallest_generator());
    std::vector<std::uint64_t> log_of(p, 0);
    std::uint64_t x = 1;
    for (std::uint64_t k = 0; k + 1 < p; ++k) {
      log_of[x] = k;
      x = x * g % p;
    }
    for (std::uint64_t e = 1; e < p; ++e) {
      ASSERT_EQ(dlog(group, from_u64(g), from_u64(e), DlogMethod::rho, e), from_u64(log_of[e]))
          << "p = " << p << ", x = " << e;
    }
  }
}

// A random instance: prime p of `bits` bits (safe or not), random base g (a
// generator or a random element), planted log y; returns true log y mod ord(g).
struct Instance {
  Group group;
  BigInt g;
  BigInt x;
  BigInt y;  // planted, reduced mod ord(g)
};

Instance random_instance(long bits, bool safe, bool generator, pqrl::Rng& rng) {
  const BigInt p =
      safe ? pqrl::dlp::random_safe_prime(bits, rng).p : pqrl::dlp::random_prime(bits, rng);
  Group group(p);
  BigInt g = generator ? group.random_generator(rng) : pqrl::dlp::random_below(rng, p - 1) + 1;
  const BigInt n = group.element_order(g);
  const BigInt y = pqrl::dlp::random_below(rng, n);
  BigInt x = group.pow(g, y);
  return {std::move(group), std::move(g), std::move(x), y};
}

TEST(Dlog, MethodsAgreeOnRandomInstancesUpTo40Bits) {
  pqrl::Rng rng(2021);
  for (long bits = 12; bits <= 40; bits += 2) {
    const int repeats = bits <= 32 ? 3 : 1;
    for (int r = 0; r < repeats; ++r) {
      for (const bool safe : {true, false}) {
        const Instance in = random_instance(bits, safe, /*generator=*/r % 2 == 0, rng);
        for (const DlogMethod method : all_methods) {
          ASSERT_EQ(dlog(in.group, in.g, in.x, method, 17 * bits + r), in.y)
              << "p = " << in.group.p() << ", g = " << in.g << ", x = " << in.x << ", method "
              << to_string(method);
        }
      }
    }
  }
}

TEST(Dlog, RhoAnswerDoesNotDependOnTheSeed) {
  pqrl::Rng rng(5);
  const Instance in = random_instance(36, true, true, rng);
  for (std::uint64_t seed = 0; seed < 8; ++seed)
    EXPECT_EQ(dlog(in.group, in.g, in.x, DlogMethod::rho, seed), in.y);
}

TEST(Dlog, WorksAtTheTopOfTheFastPath) {
  // p just below 2^64 (above 2^63: Montgomery's high-word variant) and p − 1 smooth enough.
  pqrl::Rng rng(9);
  const auto smooth = pqrl::dlp::random_smooth_prime(64, 1U << 16, rng);
  const Group group(smooth.p, smooth.p_minus_1);
  const BigInt g = group.smallest_generator();
  for (int i = 0; i < 5; ++i) {
    const BigInt y = pqrl::dlp::random_below(rng, group.order());
    for (const DlogMethod part : {DlogMethod::bsgs, DlogMethod::rho}) {
      EXPECT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, group.pow(g, y), part, i), y);
    }
  }
}

TEST(Dlog, PohligHellmanOn256BitSmoothOrdersWithBothPartSolvers) {
  pqrl::Rng rng(256);
  for (const std::uint64_t bound : {std::uint64_t{1} << 20, std::uint64_t{1000}}) {
    const auto smooth = pqrl::dlp::random_smooth_prime(256, bound, rng);
    const Group group(smooth.p, smooth.p_minus_1);
    const BigInt g = group.random_generator(rng);
    for (int i = 0; i < 3; ++i) {
      const BigInt y = pqrl::dlp::random_below(rng, group.order());
      const BigInt x = group.pow(g, y);
      EXPECT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, x, DlogMethod::bsgs), y);
      EXPECT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, x, DlogMethod::rho, i), y);
      EXPECT_EQ(dlog(group, g, x), y);
    }
  }
}

TEST(Dlog, PrimePowerOrders) {
  // Primes p = 2^a·3^b·5^c + 1 with every exponent ≥ 2: Pohlig–Hellman solves each
  // q^e part digit by digit in base q.
  int found = 0;
  for (long a = 2; a < 12 && found < 6; ++a) {
    for (long b = 2; b < 8 && found < 6; ++b) {
      for (long c = 2; c < 6 && found < 6; ++c) {
        const BigInt p = NTL::power_ZZ(2, a) * NTL::power_ZZ(3, b) * NTL::power_ZZ(5, c) + 1;
        if (!pqrl::dlp::is_prime(p)) continue;
        ++found;
        const Group group(p);
        ASSERT_EQ(group.factorization(),
                  (pqrl::dlp::Factorization{{BigInt(2), a}, {BigInt(3), b}, {BigInt(5), c}}));
        const BigInt g = group.smallest_generator();
        pqrl::Rng rng(static_cast<std::uint64_t>(found));
        for (int i = 0; i < 10; ++i) {
          const BigInt y = pqrl::dlp::random_below(rng, group.order());
          for (const DlogMethod part : {DlogMethod::bsgs, DlogMethod::rho}) {
            ASSERT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, group.pow(g, y), part, i), y) << p;
          }
        }
      }
    }
  }
  EXPECT_EQ(found, 6);
  const Group fermat(BigInt(65537));  // 2^16 + 1: one prime power
  EXPECT_EQ(fermat.factorization(), (pqrl::dlp::Factorization{{BigInt(2), 16}}));
  for (long y : {0L, 1L, 12345L, 65535L})
    EXPECT_EQ(dlog(fermat, BigInt(3), fermat.pow(BigInt(3), BigInt(y))), y);
}

TEST(Dlog, LargeGroupsUseTheGenericPath) {
  // p = 2·q·K·t + 1 above 2^64 with K = 3·5·...·47 and q a 34-bit prime: beyond the
  // 64-bit fast path, p − 1 factorable by trial division, and a prime part q that
  // both part solvers handle.
  const BigInt q = NTL::NextPrime(NTL::power2_ZZ(33) + 12345);
  BigInt K(1);
  for (long prime : {3L, 5L, 7L, 11L, 13L, 17L, 19L, 23L, 29L, 31L, 37L, 41L, 43L, 47L}) K *= prime;
  BigInt p;
  for (long t = 1;; ++t) {
    p = 2 * q * K * t + 1;
    if (pqrl::dlp::is_prime(p)) break;
  }
  ASSERT_GT(NTL::NumBits(p), 64);
  const Group group(p);  // factors p − 1 itself
  const BigInt g = group.smallest_generator();
  pqrl::Rng rng(96);
  for (int i = 0; i < 2; ++i) {
    const BigInt y = pqrl::dlp::random_below(rng, group.order());
    const BigInt x = group.pow(g, y);
    EXPECT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, x, DlogMethod::bsgs), y);
    EXPECT_EQ(pqrl::dlp::dlog_pohlig_hellman(group, g, x, DlogMethod::rho, i), y);
  }
}

TEST(Dlog, BudgetedLogIsDeterministicAndStopsWhenSpent) {
  pqrl::Rng rng(40);
  const Instance in = random_instance(40, true, true, rng);
  EXPECT_EQ(pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, 1000), std::nullopt);
  const auto solved = pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, std::uint64_t{1} << 30, 3);
  ASSERT_TRUE(solved.has_value());
  EXPECT_EQ(*solved, in.y);
  // Find the least budget that suffices (by bisection); one less must fail, and the
  // outcome at each budget is the same every time.
  std::uint64_t low = 1000;
  std::uint64_t high = std::uint64_t{1} << 30;
  while (high - low > 1) {
    const std::uint64_t mid = low + (high - low) / 2;
    (pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, mid, 3) ? high : low) = mid;
  }
  EXPECT_TRUE(pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, high, 3).has_value());
  EXPECT_FALSE(pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, high - 1, 3).has_value());
  EXPECT_FALSE(pqrl::dlp::dlog_with_budget(in.group, in.g, in.x, low, 3).has_value());
  // On the order of √q group operations for the 39-bit prime part, not far from it.
  EXPECT_GT(high, std::uint64_t{1} << 14);
  EXPECT_LT(high, std::uint64_t{1} << 25);
}

TEST(Dlog, ExpectedWorkMatchesTheMeasuredWork) {
  // The estimate against the work solve_dlog reports, for rho and BSGS on 40-bit safe
  // primes (rho: the median over seeds, which the 1.5·√q constant was measured as).
  pqrl::Rng rng(41);
  for (int k = 0; k < 3; ++k) {
    const Instance in = random_instance(40, true, true, rng);
    for (const DlogMethod method : {DlogMethod::rho, DlogMethod::pohlig_hellman}) {
      pqrl::dlp::DlogOptions options;
      options.method = method;
      const double estimate = pqrl::dlp::expected_dlog_work(in.group, in.g, options);
      std::vector<double> work;
      for (std::uint64_t seed = 0; seed < 9; ++seed) {
        options.seed = seed;
        work.push_back(
            static_cast<double>(pqrl::dlp::solve_dlog(in.group, in.g, in.x, options).work));
      }
      std::nth_element(work.begin(), work.begin() + 4, work.end());
      EXPECT_GT(estimate, work[4] / 4) << pqrl::dlp::to_string(method);
      EXPECT_LT(estimate, work[4] * 4) << pqrl::dlp::to_string(method);
    }
  }
  // A 1024-bit safe prime: about 1.5 · 2^511.5 for the 1023-bit part (no index calculus
  // above 200 bits), whatever the method asked for.
  pqrl::Rng big(7);
  const auto safe = pqrl::dlp::random_safe_prime(1024, big);
  const Group group(safe.p, safe.p_minus_1);
  const double w = pqrl::dlp::expected_dlog_work(group, group.smallest_generator());
  EXPECT_GT(w, std::exp2(511.0));
  EXPECT_LT(w, std::exp2(513.0));
  // Index calculus where auto takes it: its measured seconds at 1.8 ns a group operation
  // (48 bits: 0.027 s, about 1.5e7), far below rho's 1.5·2^23.5.
  pqrl::Rng mid(5);
  const auto p48 = pqrl::dlp::random_safe_prime(48, mid);
  const Group g48(p48.p, p48.p_minus_1);
  const double ic = pqrl::dlp::expected_dlog_work(g48, g48.smallest_generator());
  EXPECT_NEAR(ic, 0.027 / 1.8e-9, 0.1 * ic);
  EXPECT_THROW((void)pqrl::dlp::expected_dlog_work(g48, BigInt(0)), std::domain_error);
}

TEST(Dlog, BudgetRunsOutOnThe768BitOakleyPrime) {
  // RFC 2409's Oakley group 1 prime (768 bits, safe, generator 2), from its hex digits.
  const char* hex =
      "FFFFFFFFFFFFFFFFC90FDAA22168C234C4C6628B80DC1CD129024E088A67CC74020BBEA63B139B22514A0879"
      "8E3404DDEF9519B3CD3A431B302B0A6DF25F14374FE1356D6D51C245E485B576625E7EC6F44C42E9A63A3620"
      "FFFFFFFFFFFFFFFF";
  BigInt p(0);
  for (const char* c = hex; *c != 0; ++c) p = 16 * p + (*c <= '9' ? *c - '0' : *c - 'A' + 10);
  ASSERT_EQ(NTL::NumBits(p), 768);
  ASSERT_TRUE(pqrl::dlp::is_prime((p - 1) / 2));
  ASSERT_TRUE(pqrl::dlp::is_prime(p));
  const Group group(p, {{BigInt(2), 1}, {(p - 1) / 2, 1}});
  // p ≡ 7 (mod 8), so 2 is a square: it generates the subgroup of prime order q.
  EXPECT_EQ(NTL::rem(p, 8L), 7);
  EXPECT_FALSE(group.is_generator(BigInt(2)));
  EXPECT_EQ(group.element_order(BigInt(2)), (p - 1) / 2);
  pqrl::Rng rng(1);
  const BigInt x = group.pow(BigInt(2), pqrl::dlp::random_below(rng, p - 1));
  EXPECT_EQ(pqrl::dlp::dlog_with_budget(group, BigInt(2), x, 100000), std::nullopt);
  const BigInt g = group.smallest_generator();
  EXPECT_EQ(pqrl::dlp::dlog_with_budget(group, g, group.pow(g, BigInt(12345)), 100000),
            std::nullopt);
  // The 2-part alone is cheap: −1 = g^((p−1)/2) is solved within the budget.
  EXPECT_EQ(pqrl::dlp::dlog_with_budget(group, g, p - 1, 100000), (p - 1) / 2);
}

TEST(Dlog, BadInputsAreDomainErrorsNamingTheValue) {
  const Group group(BigInt(1019));  // 1018 = 2 · 509
  const BigInt g = group.smallest_generator();
  EXPECT_THAT([&] { dlog(group, g, BigInt(0)); },
              ThrowsMessage<std::domain_error>(HasSubstr("x = 0 outside [1, p-1] (p = 1019)")));
  EXPECT_THAT([&] { dlog(group, g, BigInt(1019)); },
              ThrowsMessage<std::domain_error>(HasSubstr("x = 1019 outside [1, p-1]")));
  EXPECT_THAT([&] { dlog(group, BigInt(0), BigInt(5)); },
              ThrowsMessage<std::domain_error>(HasSubstr("g = 0 outside [1, p-1]")));
  // −1 has order 2: only 1 and −1 are its powers.
  EXPECT_THAT(
      [&] { dlog(group, BigInt(1018), BigInt(5)); },
      ThrowsMessage<std::domain_error>(HasSubstr("x = 5 is not a power of g = 1018 (order 2)")));
  EXPECT_EQ(dlog(group, BigInt(1018), BigInt(1018)), 1);
  EXPECT_EQ(dlog(group, BigInt(1), BigInt(1)), 0);
  // BSGS on a 50-bit order would need a 2^25-entry table.
  pqrl::Rng rng(50);
  const auto safe = pqrl::dlp::random_safe_prime(50, rng);
  const Group big(safe.p, safe.p_minus_1);
  EXPECT_THAT([&] { dlog(big, big.smallest_generator(), BigInt(3), DlogMethod::bsgs); },
              ThrowsMessage<std::domain_error>(HasSubstr("baby-step giant-step on the order")));
  EXPECT_THAT([] { pqrl::dlp::parse_dlog_method("shor"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("method 'shor' is not one of")));
  EXPECT_EQ(pqrl::dlp::parse_dlog_method("pohlig-hellman"), DlogMethod::pohlig_hellman);
}

}  // namespace
