// Index calculus against independent truths: enumeration (brute force) on small
// primes, planted logs and rho/BSGS up to 48 bits, PARI/GP's znlog (index_calculus_pari_test.cpp);
// the precomputation file round trip and its refusals; determinism over threads; budgets.
#include "pqrl/dlp/index_calculus.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/primes.hpp"
#include "tests/dlp/brute_force.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::DlogMethod;
using pqrl::dlp::DlogOptions;
using pqrl::dlp::from_u64;
using pqrl::dlp::Group;
using pqrl::dlp::IndexCalculusOptions;
using pqrl::dlp::IndexCalculusTable;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

BigInt ic_dlog(const Group& group, const BigInt& g, const BigInt& x, std::uint64_t seed = 0) {
  return pqrl::dlp::dlog(group, g, x, DlogMethod::index_calculus, seed);
}

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "pqrl_ic_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(IndexCalculus, EveryLogMatchesEnumerationOnSmallPrimes) {
  // Primes just above 2^16 .. 2^18, safe and not: a table of all logs by enumeration,
  // then index calculus on a generator and on a square (order (p−1)/2).
  for (const std::uint64_t p : {65543ULL, 65609ULL, 131267ULL, 262147ULL}) {
    const Group group(from_u64(p));
    const std::uint64_t g = NTL::conv<long>(group.smallest_generator());
    std::vector<std::uint64_t> log_of(p, 0);
    std::uint64_t x = 1;
    for (std::uint64_t k = 0; k + 1 < p; ++k) {
      log_of[x] = k;
      x = x * g % p;
    }
    pqrl::Rng rng(p);
    for (int i = 0; i < 40; ++i) {
      const std::uint64_t target =
          i < 3 ? std::uint64_t{1} + i * (p - 2) / 2 : 1 + pqrl::uniform_below(rng, p - 1);
      ASSERT_EQ(ic_dlog(group, from_u64(g), from_u64(target), i), from_u64(log_of[target]))
          << "p = " << p << ", x = " << target;
      // Base g² has order (p−1)/2; x = target² is in its subgroup.
      const std::uint64_t g2 = g * g % p;
      const std::uint64_t t2 = target * target % p;
      const auto expected = pqrl::dlp::testing::brute_log(g2, t2, p);
      ASSERT_TRUE(expected.has_value());
      ASSERT_EQ(ic_dlog(group, from_u64(g2), from_u64(t2), i), from_u64(*expected))
          << "p = " << p << ", g = " << g2 << ", x = " << t2;
    }
  }
}

TEST(IndexCalculus, AgreesWithPlantedLogsAndRhoUpTo48Bits) {
  pqrl::Rng rng(48);
  for (const long bits : {24L, 32L, 40L, 48L}) {
    for (int prime = 0; prime < 2; ++prime) {
      const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
      const Group group(safe.p, safe.p_minus_1);
      const BigInt g = group.random_generator(rng);
      IndexCalculusOptions options;
      options.seed = static_cast<std::uint64_t>(bits);
      options.min_part_bits = 10;
      const IndexCalculusTable table = IndexCalculusTable::build(group, g, options);
      DlogOptions with_table;
      with_table.table = &table;
      for (int i = 0; i < 12; ++i) {
        const BigInt y = pqrl::dlp::random_below(rng, group.order());
        const BigInt x = group.pow(g, y);
        with_table.seed = static_cast<std::uint64_t>(i);
        const auto result = pqrl::dlp::solve_dlog(group, g, x, with_table);
        ASSERT_TRUE(result.y.has_value());
        EXPECT_EQ(*result.y, y) << "p = " << group.p() << ", x = " << x;
        EXPECT_EQ(result.method_used, DlogMethod::index_calculus);
        if (i < 3) {
          const DlogMethod other = bits <= 40 ? DlogMethod::bsgs : DlogMethod::rho;
          EXPECT_EQ(pqrl::dlp::dlog(group, g, x, other, i), y) << to_string(other);
        }
      }
    }
  }
}

// The descent by lattice sieve on primes of 64–96 bits (one build each, ~1.5 s CPU
// in all), many planted targets: each log exact, and a further log far cheaper
// than the build (the point of the reusable table).
TEST(IndexCalculus, LatticeDescentAgreesWithPlantedLogsUpTo96Bits) {
  pqrl::Rng rng(96);
  for (const long bits : {64L, 80L, 96L}) {
    const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
    const Group group(safe.p, safe.p_minus_1);
    const BigInt g = group.random_generator(rng);
    IndexCalculusOptions options;
    options.seed = static_cast<std::uint64_t>(bits);
    const IndexCalculusTable table = IndexCalculusTable::build(group, g, options);
    DlogOptions with_table;
    with_table.table = &table;
    for (int i = 0; i < 30; ++i) {
      const BigInt y = pqrl::dlp::random_below(rng, group.order());
      const BigInt x = group.pow(g, y);
      with_table.seed = static_cast<std::uint64_t>(i);
      const auto result = pqrl::dlp::solve_dlog(group, g, x, with_table);
      ASSERT_TRUE(result.y.has_value());
      EXPECT_EQ(*result.y, y) << "p = " << group.p() << ", x = " << x;
      EXPECT_LT(result.work, table.cost().work / 20) << "p = " << group.p();
    }
  }
}

TEST(IndexCalculus, SameLogsAndWorkForAnyThreadCount) {
  pqrl::Rng rng(7);
  const auto safe = pqrl::dlp::random_safe_prime(56, rng);
  const Group group(safe.p, safe.p_minus_1);
  const BigInt g = group.smallest_generator();
  IndexCalculusOptions one;
  one.seed = 5;
  IndexCalculusOptions two = one;
  two.threads = 2;
  const IndexCalculusTable a = IndexCalculusTable::build(group, g, one);
  const IndexCalculusTable b = IndexCalculusTable::build(group, g, two);
  EXPECT_EQ(a.cost().work, b.cost().work);
  EXPECT_EQ(a.cost().relations, b.cost().relations);
  EXPECT_EQ(a.cost().chunks, b.cost().chunks);
  EXPECT_EQ(a.known_primes(), b.known_primes());
  for (int i = 0; i < 5; ++i) {
    const BigInt x = pqrl::dlp::random_below(rng, group.p() - 1) + 1;
    EXPECT_EQ(a.part_logs(x, i), b.part_logs(x, i));
  }
  // The saved files agree except for the wall time in the cost line.
  const auto strip_time = [](std::string text) {
    const auto at = text.find("\ncost ");
    const auto end = text.find('\n', at + 1);
    const auto last_space = text.rfind(' ', end);
    text.erase(last_space, end - last_space);
    return text.substr(0, text.rfind("checksum"));
  };
  a.save(temp_file("threads1.txt"));
  b.save(temp_file("threads2.txt"));
  EXPECT_EQ(strip_time(read_all(temp_file("threads1.txt"))),
            strip_time(read_all(temp_file("threads2.txt"))));
}

TEST(IndexCalculus, LoadedTableGivesTheSameLogsAsAFreshOne) {
  pqrl::Rng rng(11);
  const auto safe = pqrl::dlp::random_safe_prime(52, rng);
  const Group group(safe.p, safe.p_minus_1);
  const BigInt g = group.random_generator(rng);
  const IndexCalculusTable fresh = IndexCalculusTable::build(group, g);
  const auto path = temp_file("table52.txt");
  fresh.save(path);
  const IndexCalculusTable loaded = IndexCalculusTable::load(path, group, g);
  EXPECT_EQ(loaded.parts(), fresh.parts());
  EXPECT_EQ(loaded.known_primes(), fresh.known_primes());
  EXPECT_EQ(loaded.cost().relations, fresh.cost().relations);
  DlogOptions options;
  options.table = &loaded;
  for (int i = 0; i < 10; ++i) {
    const BigInt y = pqrl::dlp::random_below(rng, group.order());
    const BigInt x = group.pow(g, y);
    EXPECT_EQ(loaded.part_logs(x, i), fresh.part_logs(x, i));
    options.seed = static_cast<std::uint64_t>(i);
    const auto result = pqrl::dlp::solve_dlog(group, g, x, options);
    ASSERT_TRUE(result.y.has_value());
    EXPECT_EQ(*result.y, y);
  }
  // No temporary file is left beside the table.
  for (const auto& entry : std::filesystem::directory_iterator(path.parent_path())) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp.")));
  }
}

TEST(IndexCalculus, CorruptOrMismatchedFilesAreRefused) {
  pqrl::Rng rng(13);
  const auto safe = pqrl::dlp::random_safe_prime(44, rng);
  const Group group(safe.p, safe.p_minus_1);
  const BigInt g = group.smallest_generator();
  const auto path = temp_file("table44.txt");
  IndexCalculusTable::build(group, g).save(path);
  const std::string text = read_all(path);

  // Another generator of the same p.
  BigInt other_g = g + 1;
  while (!group.is_generator(other_g)) other_g += 1;
  EXPECT_THAT(
      [&] { IndexCalculusTable::load(path, group, other_g); },
      ThrowsMessage<std::invalid_argument>(HasSubstr(
          "is for g = " + pqrl::dlp::to_string(g) + ", not g = " + pqrl::dlp::to_string(other_g))));
  // Another p.
  const auto other = pqrl::dlp::random_safe_prime(44, rng);
  const Group other_group(other.p, other.p_minus_1);
  EXPECT_THAT([&] { IndexCalculusTable::load(path, other_group, g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is for p = ")));

  auto write = [&](const std::string& name, const std::string& contents) {
    const auto p = temp_file(name);
    std::ofstream(p, std::ios::binary) << contents;
    return p;
  };
  // One digit of one log changed: the checksum no longer matches.
  std::string flipped = text;
  const auto at = flipped.find("\nprimes ");
  const auto digit = flipped.find_first_of("0123456789", flipped.find('\n', at + 1) + 3);
  flipped[digit] = flipped[digit] == '1' ? '2' : '1';
  EXPECT_THAT([&] { IndexCalculusTable::load(write("flipped.txt", flipped), group, g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("checksum mismatch")));
  // Truncated, another version, not a table at all, missing.
  EXPECT_THAT(
      [&] {
        IndexCalculusTable::load(write("cut.txt", text.substr(0, text.size() / 2)), group, g);
      },
      ThrowsMessage<std::invalid_argument>(HasSubstr("corrupt")));
  std::string v2 = text;
  v2.replace(v2.find(" 1\n"), 3, " 2\n");
  EXPECT_THAT([&] { IndexCalculusTable::load(write("v2.txt", v2), group, g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("format version 2")));
  EXPECT_THAT([&] { IndexCalculusTable::load(write("junk.txt", "hello\n"), group, g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a pqrl table")));
  EXPECT_THAT([&] { IndexCalculusTable::load(temp_file("missing.txt"), group, g); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cannot open precomputation file")));
  // A table used with the wrong group through dlog.
  const IndexCalculusTable table = IndexCalculusTable::load(path, group, g);
  DlogOptions options;
  options.table = &table;
  EXPECT_THAT([&] { pqrl::dlp::solve_dlog(group, other_g, other_g, options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("the precomputation is for p = ")));
}

TEST(IndexCalculus, BudgetStopsDeterministicallyAtTheSameWork) {
  pqrl::Rng rng(21);
  const auto safe = pqrl::dlp::random_safe_prime(40, rng);
  const Group group(safe.p, safe.p_minus_1);
  const BigInt g = group.smallest_generator();
  const BigInt y = pqrl::dlp::random_below(rng, group.order());
  const BigInt x = group.pow(g, y);
  DlogOptions options;
  options.method = DlogMethod::index_calculus;
  options.seed = 3;
  const auto full = pqrl::dlp::solve_dlog(group, g, x, options);
  ASSERT_TRUE(full.y.has_value());
  EXPECT_EQ(*full.y, y);
  EXPECT_EQ(full.method_used, DlogMethod::index_calculus);
  EXPECT_GT(full.work, 1000U);
  // Exactly the reported work suffices; one unit less runs out, reported as such.
  options.budget = full.work;
  EXPECT_EQ(pqrl::dlp::solve_dlog(group, g, x, options).y, full.y);
  options.budget = full.work - 1;
  const auto short_of = pqrl::dlp::solve_dlog(group, g, x, options);
  EXPECT_FALSE(short_of.y.has_value());
  EXPECT_GE(short_of.work, full.work - 1);
  options.budget = full.work / 10;
  const auto early = pqrl::dlp::solve_dlog(group, g, x, options);
  EXPECT_FALSE(early.y.has_value());
  EXPECT_EQ(pqrl::dlp::solve_dlog(group, g, x, options).work, early.work);
  options.threads = 2;
  EXPECT_EQ(pqrl::dlp::solve_dlog(group, g, x, options).work, early.work);
}

TEST(IndexCalculus, AutomaticPicksIndexCalculusOnlyWhereItIsFaster) {
  pqrl::Rng rng(64);
  const auto big = pqrl::dlp::random_safe_prime(64, rng);
  const Group group(big.p, big.p_minus_1);
  const BigInt g = group.smallest_generator();
  const BigInt y = pqrl::dlp::random_below(rng, group.order());
  const auto result = pqrl::dlp::solve_dlog(group, g, group.pow(g, y));
  ASSERT_TRUE(result.y.has_value());
  EXPECT_EQ(*result.y, y);
  EXPECT_EQ(result.method_used, DlogMethod::index_calculus);
  const auto small = pqrl::dlp::random_safe_prime(32, rng);
  const Group small_group(small.p, small.p_minus_1);
  const auto small_result =
      pqrl::dlp::solve_dlog(small_group, BigInt(small_group.smallest_generator()), BigInt(2));
  EXPECT_EQ(small_result.method_used, DlogMethod::pohlig_hellman);
}

TEST(IndexCalculus, RefusesWhatItCannotDo) {
  const Group tiny(BigInt(65521));  // below 2^16
  EXPECT_THAT([&] { ic_dlog(tiny, BigInt(17), BigInt(3)); },
              ThrowsMessage<std::domain_error>(HasSubstr("index calculus needs 2^16 < p < 2^200")));
  // A smooth p − 1: no part of 24 bits or more to cover.
  pqrl::Rng rng(1);
  const auto smooth = pqrl::dlp::random_smooth_prime(60, 1000, rng);
  const Group group(smooth.p, smooth.p_minus_1);
  EXPECT_THAT(
      [&] { IndexCalculusTable::build(group, group.smallest_generator()); },
      ThrowsMessage<std::domain_error>(HasSubstr("has no prime factor of at least 24 bits")));
  EXPECT_THAT([&] { pqrl::dlp::parse_dlog_method("index"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'index' is not one of")));
  EXPECT_EQ(pqrl::dlp::parse_dlog_method("index-calculus"), DlogMethod::index_calculus);
  IndexCalculusOptions bad;
  bad.threads = 0;
  const auto safe = pqrl::dlp::random_safe_prime(40, rng);
  const Group g40(safe.p, safe.p_minus_1);
  EXPECT_THAT([&] { IndexCalculusTable::build(g40, g40.smallest_generator(), bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("threads = 0")));
}

TEST(IndexCalculus, SmoothnessRuleGrowsWithP) {
  std::uint32_t last_b = 0;
  for (long bits = 16; bits <= 200; bits += 8) {
    const auto params = pqrl::dlp::default_index_calculus_params(bits);
    EXPECT_GE(params.smoothness_bound, last_b) << bits;
    EXPECT_GE(params.large_prime_bound, params.smoothness_bound) << bits;
    last_b = params.smoothness_bound;
  }
}

}  // namespace
