#include "pqrl/dlp/bigint.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

using pqrl::dlp::BigInt;

TEST(Bigint, DecimalRoundTripOfLargeValues) {
  const std::string text = "3317044064679887385961981";
  EXPECT_EQ(pqrl::dlp::to_string(pqrl::dlp::parse_bigint(text)), text);
  EXPECT_EQ(pqrl::dlp::to_string(pqrl::dlp::parse_bigint("-17")), "-17");
}

TEST(Bigint, RejectsNonDecimalTextNamingIt) {
  try {
    pqrl::dlp::parse_bigint("12a3", "--p");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--p '12a3'"));
  }
  EXPECT_THROW(pqrl::dlp::parse_bigint(""), std::invalid_argument);
  EXPECT_THROW(pqrl::dlp::parse_bigint("-"), std::invalid_argument);
  EXPECT_THROW(pqrl::dlp::parse_bigint(" 5"), std::invalid_argument);
}

TEST(Bigint, U64ConversionsRoundTripAtTheEdges) {
  for (std::uint64_t v :
       {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1} << 63, ~std::uint64_t{0}}) {
    EXPECT_EQ(pqrl::dlp::to_u64(pqrl::dlp::from_u64(v)), v);
  }
  EXPECT_EQ(pqrl::dlp::to_string(pqrl::dlp::from_u64(~std::uint64_t{0})), "18446744073709551615");
  EXPECT_THROW(pqrl::dlp::to_u64(pqrl::dlp::parse_bigint("18446744073709551616")),
               std::out_of_range);
  EXPECT_THROW(pqrl::dlp::to_u64(BigInt(-1)), std::out_of_range);
}

TEST(Bigint, RandomBelowStaysInRangeAndIsUniformOnSmallBound) {
  pqrl::Rng rng(5);
  const BigInt n(10);
  std::vector<int> counts(10, 0);
  constexpr int draws = 50000;
  for (int i = 0; i < draws; ++i) {
    const BigInt v = pqrl::dlp::random_below(rng, n);
    ASSERT_TRUE(v >= 0 && v < n);
    ++counts[NTL::conv<long>(v)];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / 10.0) * (c - draws / 10.0) / (draws / 10.0);
  EXPECT_LT(chi2, 27.9);  // 9 degrees of freedom, P ≈ 0.001
  EXPECT_THROW(pqrl::dlp::random_below(rng, BigInt(0)), std::invalid_argument);
}

TEST(Bigint, RandomBitsExactHasTheRequestedLength) {
  pqrl::Rng rng(6);
  for (long bits : {1L, 2L, 63L, 64L, 65L, 521L, 2048L}) {
    EXPECT_EQ(NTL::NumBits(pqrl::dlp::random_bits_exact(rng, bits)), bits);
  }
  EXPECT_THROW(pqrl::dlp::random_bits_exact(rng, 0), std::invalid_argument);
}

TEST(Bigint, SameSeedSameDraws) {
  pqrl::Rng a(99), b(99);
  const BigInt n = pqrl::dlp::parse_bigint("123456789012345678901234567890");
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(pqrl::dlp::random_below(a, n), pqrl::dlp::random_below(b, n));
}

}  // namespace

TEST(Bigint, ParseRefusesTooManyDigitsAndQuotesLongTextShortly) {
  const std::string most(pqrl::dlp::max_decimal_digits, '7');
  const std::string negative = '-' + most;
  EXPECT_EQ(pqrl::dlp::to_string(pqrl::dlp::parse_bigint(negative)), negative);
  try {
    (void)pqrl::dlp::parse_bigint(most + '7', "--p");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("has 100001 digits, more than 100000"));
    EXPECT_LT(std::string(e.what()).size(), 200u);
  }
  try {
    std::string text(1000000, '1');
    text += "x\x01";
    (void)pqrl::dlp::parse_bigint(text, "--g");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--g '1111111111111111111111111111111111111111... "
                                               "(1000002 characters)' is not a decimal integer"));
  }
  try {
    (void)pqrl::dlp::parse_bigint(std::string("1\x01", 2), "--x");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--x '1?'"));
  }
}
