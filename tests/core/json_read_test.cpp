#include "pqrl/core/json_read.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;
using pqrl::JsonFields;
using pqrl::parse_json_file;
using pqrl::parse_json_text;
using ::testing::HasSubstr;
using ::testing::Not;

// The message of the std::invalid_argument `body` throws (fails the test if none).
template <class Body>
std::string refusal(Body body) {
  try {
    body();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return {};
}

// A message a person reads: no C++ names, none of nlohmann's exception text.
void expect_plain(const std::string& message) {
  EXPECT_THAT(message, Not(HasSubstr("::"))) << message;
  EXPECT_THAT(message, Not(HasSubstr("json.exception"))) << message;
  EXPECT_THAT(message, Not(HasSubstr("[json"))) << message;
}

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("pqrl_json_read_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  }
};

TEST(ParseJson, SyntaxErrorsNameTheSourceAndPositionInPlainWords) {
  const std::string m = refusal([] { parse_json_text("{\n  \"a\": tru\n}", "model 'm.json'"); });
  EXPECT_THAT(m, HasSubstr("model 'm.json' is not valid JSON: invalid literal at line 2"));
  expect_plain(m);
  const std::string end = refusal([] { parse_json_text("[1,", "config"); });
  EXPECT_THAT(end, HasSubstr("config is not valid JSON: unexpected end of input"));
  EXPECT_THAT(end, HasSubstr("line 1, column 4"));
  expect_plain(end);
  const std::string overflow = refusal([] { parse_json_text("[1e400]", "config"); });
  EXPECT_THAT(overflow, HasSubstr("config is not valid JSON: number overflow"));
  expect_plain(overflow);
  // Control bytes echoed from the input are replaced.
  const std::string binary = refusal([] { parse_json_text(std::string("\"\x01\"", 3), "x"); });
  EXPECT_THAT(binary, HasSubstr("x is not valid JSON"));
  expect_plain(binary);
}

TEST(ParseJson, DepthLimitRefusesDeepNestingWithoutCrashing) {
  EXPECT_EQ(parse_json_text(nested(64), "x").dump(), nested(64));
  const std::string m = refusal([] { parse_json_text(nested(65), "cell 'c.json'"); });
  EXPECT_THAT(m, HasSubstr("cell 'c.json' nests arrays or objects deeper than the limit of 64"));
  expect_plain(m);
  // The issue's file: 100,000 levels parse with nlohmann and overflow the stack on dump().
  EXPECT_THAT(refusal([] { parse_json_text(nested(100000), "x"); }), HasSubstr("deeper than"));
  std::string deep_object;
  for (int i = 0; i < 1000; ++i) deep_object += "{\"a\":";
  deep_object += '1';
  deep_object.append(1000, '}');
  EXPECT_THAT(refusal([&] { parse_json_text(deep_object, "x"); }), HasSubstr("deeper than"));
  EXPECT_EQ(parse_json_text(nested(3), "x", pqrl::JsonLimits{1000, 3}).dump(), nested(3));
  EXPECT_THAT(refusal([] {
                parse_json_text(nested(4), "x", pqrl::JsonLimits{1000, 3});
              }),
              HasSubstr("limit of 3 levels"));
}

TEST(ParseJson, FilesBeyondTheSizeLimitAreRefused) {
  Scratch s;
  std::string text(2003, ' ');
  text.front() = '[';
  text[2001] = '1';
  text.back() = ']';
  const auto big = s.write("big.json", text);
  const std::string m = refusal([&] { parse_json_file(big, "model", pqrl::JsonLimits{1000, 64}); });
  EXPECT_THAT(m, HasSubstr("model '" + big.string() + "' is larger than the limit of 1000 bytes"));
  EXPECT_EQ(parse_json_file(big, "model", pqrl::JsonLimits{2003, 64}).dump(), "[1]");
}

TEST(ParseJson, FifoAndMissingFilesAreRefusedAtOnce) {
  Scratch s;
  const fs::path fifo = s.dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  try {
    parse_json_file(fifo, "model");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("cannot read model '" + fifo.string() + "': not a regular file"));
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  try {
    parse_json_file(s.dir / "none.json", "checkpoint");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open checkpoint '"));
    EXPECT_THAT(e.what(), HasSubstr("no such file"));
  }
}

TEST(JsonFields, IntegersAreNeverNarrowed) {
  const auto j = nlohmann::json::parse(
      R"({"big": 4294967301, "frac": 4.7, "neg": -1, "huge": 1e30, "thousand": 1e3, "two": 2.0,
          "max": 18446744073709551615, "t": true, "s": "x"})");
  JsonFields f(j, "model");
  int i = 0;
  std::uint64_t u = 0;
  std::string m = refusal([&] { f.read("big", i); });
  EXPECT_THAT(
      m,
      HasSubstr("model: field 'big' is not an integer in [-2147483648, 2147483647]: 4294967301"));
  expect_plain(m);
  EXPECT_THAT(refusal([&] { f.read("frac", i); }),
              HasSubstr("field 'frac' is not an integer in [-2147483648, 2147483647]: 4.7"));
  EXPECT_THAT(refusal([&] { f.read("neg", u); }),
              HasSubstr("field 'neg' is not an integer in [0, 18446744073709551615]"));
  EXPECT_THAT(refusal([&] { f.read("huge", u); }),
              HasSubstr("field 'huge' is not an integer in [0, 18446744073709551615]: 1e+30"));
  EXPECT_THAT(refusal([&] { f.read("t", i); }),
              HasSubstr("field 't' is not an integer in [-2147483648, 2147483647]: true"));
  EXPECT_THAT(refusal([&] { f.read("s", u); }),
              HasSubstr("field 's' is not an integer in [0, 18446744073709551615]: \"x\""));
  EXPECT_EQ(i, 0);  // a refused read leaves the value alone
  EXPECT_TRUE(f.read("thousand", i));
  EXPECT_EQ(i, 1000);
  EXPECT_TRUE(f.read("two", u));
  EXPECT_EQ(u, 2u);
  EXPECT_TRUE(f.read("max", u));
  EXPECT_EQ(u, std::numeric_limits<std::uint64_t>::max());
  EXPECT_THAT(refusal([&] { (void)f.required<int>("two", 3, 5); }),
              HasSubstr("field 'two' = 2.0 is outside [3, 5]"));
  double d = 0.0;
  EXPECT_THAT(refusal([&] { f.read("s", d); }), HasSubstr("expected a number"));
  EXPECT_TRUE(f.read("frac", d));
  EXPECT_EQ(d, 4.7);
}

TEST(JsonFields, UnknownMissingAndNestedFieldsAreNamedByPath) {
  const auto j = nlohmann::json::parse(R"({"sl": {"gamma": 0.9, "gama": 1}, "list": [1, "2"]})");
  JsonFields top(j, "config 'c.json'");
  const auto* sl = top.child("sl");
  ASSERT_NE(sl, nullptr);
  JsonFields f(*sl, top.context(), "sl");
  double gamma = 0.0;
  EXPECT_TRUE(f.read("gamma", gamma));
  EXPECT_THAT(refusal([&] { f.finish(); }), HasSubstr("config 'c.json': unknown field 'sl.gama'"));
  EXPECT_THAT(refusal([&] { (void)top.required<int>("seeds"); }),
              HasSubstr("config 'c.json': missing field 'seeds'"));
  EXPECT_THAT(refusal([&] { (void)top.required<std::vector<int>>("list"); }),
              HasSubstr("field 'list[1]' is not an integer in [-2147483648, 2147483647]: \"2\""));
  top.finish();  // every field was asked about
  EXPECT_THAT(refusal([] { JsonFields(nlohmann::json::array(), "model"); }),
              HasSubstr("model: expected a JSON object, not []"));
}

TEST(JsonFields, MessagesFromCheckersTakeTheFileAsContext) {
  const std::string m = refusal([] {
    pqrl::with_json_context("model 'm.json'", []() -> int {
      throw std::invalid_argument("parse_topology: unknown topology 'ring'");
    });
  });
  EXPECT_EQ(m, "model 'm.json': unknown topology 'ring'");
}

TEST(ParseJson, ErrorsCarryTheReasonAndPositionForOtherWordings) {
  try {
    parse_json_text("{\n  \"a\": tru\n}", "model 'm.json'");
    ADD_FAILURE();
  } catch (const pqrl::JsonParseError& e) {
    EXPECT_EQ(e.line(), 2U);
    EXPECT_GT(e.column(), 1U);
    EXPECT_EQ(std::string(e.what()), "model 'm.json' " + std::string("is ") + e.reason());
    EXPECT_THAT(e.reason(), HasSubstr("not valid JSON: invalid literal"));
  }
  try {
    parse_json_text(std::string(100, '['), "x");
    ADD_FAILURE();
  } catch (const pqrl::JsonParseError& e) {
    EXPECT_EQ(e.line(), 0U);
    EXPECT_EQ(e.reason(), "nests arrays or objects deeper than the limit of 64 levels");
  }
}

}  // namespace
