// The dlp command group's contract: plain output is only the value, --json one
// object, bad input exit 2 with one stderr line naming the value. Answers are
// checked with the library (primality, powers), not against recorded output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>

#include "pqrl/dlp/concept.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/dlp/primality.hpp"
#include "tests/examples/cli_runner.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::dlp::parse_bigint;
using pqrl::testing::run_pqrl;
using ::testing::HasSubstr;

// The single line of plain output, without its newline.
std::string value_of(const pqrl::testing::CliResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  return r.out.substr(0, r.out.find('\n'));
}

void expect_bad_input(const std::string& args, const std::string& named) {
  const auto r = run_pqrl(args);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(named)) << args;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(DlpCommands, EveryCommandHasHelp) {
  const std::pair<const char*, const char*> commands[] = {{"isprime", "N"},
                                                          {"prime", "--smooth"},
                                                          {"generator", "--random"},
                                                          {"dlog", "--method"},
                                                          {"label", "--s"}};
  for (const auto& [command, option] : commands) {
    const auto r = run_pqrl(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_THAT(r.out, HasSubstr(option)) << command;
    EXPECT_THAT(r.out, HasSubstr("--json")) << command;
  }
  EXPECT_THAT(run_pqrl("--help").out, HasSubstr("generator"));
}

TEST(DlpCommands, IsprimeAnswersPrimeOrComposite) {
  EXPECT_EQ(value_of(run_pqrl("isprime 170141183460469231731687303715884105727")),
            "prime");                                                      // 2^127 − 1
  EXPECT_EQ(value_of(run_pqrl("isprime 18446744073709551557")), "prime");  // 2^64 − 59
  EXPECT_EQ(value_of(run_pqrl("isprime 3317044064679887385961981")), "composite");
  EXPECT_EQ(value_of(run_pqrl("isprime 561")), "composite");
  EXPECT_EQ(value_of(run_pqrl("isprime 1")), "composite");
  const auto j = nlohmann::json::parse(run_pqrl("isprime 2305843009213693951 --json").out);
  EXPECT_EQ(j.at("n"), "2305843009213693951");
  EXPECT_EQ(j.at("prime"), true);
  expect_bad_input("isprime 12a", "'12a'");
}

TEST(DlpCommands, PrimeHasTheRequestedKindAndBits) {
  const BigInt p = parse_bigint(value_of(run_pqrl("prime --bits 64 --safe --seed 1")));
  EXPECT_EQ(NTL::NumBits(p), 64);
  EXPECT_TRUE(pqrl::dlp::is_prime(p));
  EXPECT_TRUE(pqrl::dlp::is_prime((p - 1) / 2));
  EXPECT_EQ(run_pqrl("prime --bits 64 --safe --seed 1").out,
            run_pqrl("prime --bits 64 --safe --seed 1").out);
  EXPECT_NE(run_pqrl("prime --bits 64 --safe --seed 2").out,
            run_pqrl("prime --bits 64 --safe --seed 1").out);

  const BigInt q = parse_bigint(value_of(run_pqrl("prime --bits 200 --seed 4")));
  EXPECT_EQ(NTL::NumBits(q), 200);
  EXPECT_TRUE(NTL::ProbPrime(q, 40));

  const auto j =
      nlohmann::json::parse(run_pqrl("prime --bits 128 --smooth 1000 --seed 3 --json").out);
  const BigInt s = parse_bigint(j.at("p").get<std::string>());
  EXPECT_EQ(j.at("bits"), 128);
  EXPECT_EQ(j.at("kind"), "smooth");
  BigInt product(1);
  for (const auto& pp : j.at("p_minus_1")) {
    const BigInt prime = parse_bigint(pp.at("prime").get<std::string>());
    EXPECT_LT(prime, 1000);
    EXPECT_TRUE(NTL::ProbPrime(prime, 40));
    product *= NTL::power(prime, pp.at("exponent").get<long>());
  }
  EXPECT_EQ(product, s - 1);
  EXPECT_TRUE(NTL::ProbPrime(s, 40));

  const auto safe = nlohmann::json::parse(run_pqrl("prime --bits 100 --safe --json").out);
  EXPECT_EQ(safe.at("kind"), "safe");
  EXPECT_EQ(safe.at("p_minus_1").size(), 2U);
  EXPECT_EQ(safe.at("p_minus_1")[0].at("prime"), "2");

  expect_bad_input("prime --bits 1", "bits 1 outside");
  expect_bad_input("prime --bits 64 --safe --smooth 1000", "--smooth");
  expect_bad_input("prime --bits 64 --smooth 7", "smoothness bound 7");
  expect_bad_input("prime --bits x", "x");
}

TEST(DlpCommands, GeneratorIsTheSmallestOrARandomOne) {
  EXPECT_EQ(value_of(run_pqrl("generator --p 1000000007")), "5");
  EXPECT_EQ(value_of(run_pqrl("generator --p 2305843009213693951")), "37");
  const pqrl::dlp::Group group(BigInt(1000000007));
  const BigInt g = parse_bigint(value_of(run_pqrl("generator --p 1000000007 --random --seed 3")));
  EXPECT_TRUE(group.is_generator(g));
  const auto j =
      nlohmann::json::parse(run_pqrl("generator --p 1000000007 --random --seed 3 --json").out);
  EXPECT_EQ(j.at("g"), pqrl::dlp::to_string(g));
  EXPECT_EQ(j.at("random"), true);
  expect_bad_input("generator --p 15", "p = 15 is not prime");
  expect_bad_input("generator --p 1000000007 --seed 3", "--seed");  // --seed needs --random
}

TEST(DlpCommands, DlogReturnsTheLogWithEveryMethod) {
  const pqrl::dlp::Group group(BigInt(1000000007));
  const BigInt y = parse_bigint("123456789");
  const BigInt x = group.pow(BigInt(5), y);
  const std::string base = "dlog --p 1000000007 --g 5 --x " + pqrl::dlp::to_string(x);
  for (const char* method : {"auto", "bsgs", "rho", "pohlig-hellman", "index-calculus"}) {
    EXPECT_EQ(value_of(run_pqrl(base + " --method " + method)), "123456789") << method;
  }
  const auto j = nlohmann::json::parse(run_pqrl(base + " --json").out);
  EXPECT_EQ(j.at("y"), "123456789");
  EXPECT_EQ(j.at("method"), "auto");
  expect_bad_input("dlog --p 1000000007 --g 5 --x 0", "x = 0 outside [1, p-1]");
  expect_bad_input("dlog --p 1000000007 --g 5 --x 1000000007", "x = 1000000007 outside");
  expect_bad_input("dlog --p 1000000007 --g 1000000006 --x 5",
                   "x = 5 is not a power of g = 1000000006");
  expect_bad_input(base + " --method shor", "'shor'");
  expect_bad_input("dlog --p 1000000008 --g 5 --x 3", "p = 1000000008 is not prime");
}

TEST(DlpCommands, LabelIsTheConceptOfLiuEtAl) {
  const pqrl::dlp::Group group(BigInt(1019));
  const pqrl::dlp::Concept f(group, BigInt(2), BigInt(700));
  for (long y : {0L, 1L, 199L, 200L, 700L, 1017L}) {
    const BigInt x = group.pow(BigInt(2), BigInt(y));
    const std::string args = "label --p 1019 --g 2 --s 700 --x " + pqrl::dlp::to_string(x);
    const int expected = f.label_of_log(BigInt(y));
    EXPECT_EQ(value_of(run_pqrl(args)), expected > 0 ? "+1" : "-1") << y;
    EXPECT_EQ(nlohmann::json::parse(run_pqrl(args + " --json").out).at("label"), expected);
  }
  // +1 exactly on logs 700..1208 mod 1018, i.e. 700..1017 and 0..190.
  EXPECT_EQ(value_of(run_pqrl("label --p 1019 --g 2 --s 700 --x 1")), "+1");  // log 0
  expect_bad_input("label --p 1019 --g 4 --s 0 --x 3", "g = 4 does not generate");
  expect_bad_input("label --p 1019 --g 2 --s 1018 --x 3", "s = 1018 outside [0, p-2]");
}

TEST(DlpCommands, DlogByIndexCalculusReportsMethodWorkAndTime) {
  // A 48-bit safe prime: index calculus answers, --json reports what ran.
  const BigInt p = parse_bigint(value_of(run_pqrl("prime --bits 48 --safe --seed 5")));
  const pqrl::dlp::Group group(p, {{BigInt(2), 1}, {(p - 1) / 2, 1}});
  const BigInt g = group.smallest_generator();
  const BigInt y = (p - 1) / 3;
  const BigInt x = group.pow(g, y);
  const std::string base =
      "dlog --p " + pqrl::dlp::to_string(p) + " --g " + pqrl::dlp::to_string(g);
  const std::string solve = base + " --x " + pqrl::dlp::to_string(x);
  EXPECT_EQ(value_of(run_pqrl(solve + " --method index-calculus")), pqrl::dlp::to_string(y));
  const auto j =
      nlohmann::json::parse(run_pqrl(solve + " --method index-calculus --json --threads 2").out);
  EXPECT_EQ(j.at("y"), pqrl::dlp::to_string(y));
  EXPECT_EQ(j.at("method"), "index-calculus");
  EXPECT_EQ(j.at("method_used"), "index-calculus");
  EXPECT_EQ(j.at("outcome"), "solved");
  EXPECT_GT(j.at("work").get<std::uint64_t>(), 0U);
  EXPECT_GE(j.at("seconds").get<double>(), 0.0);
  const auto rho = nlohmann::json::parse(run_pqrl(solve + " --method rho --json").out);
  EXPECT_EQ(rho.at("method_used"), "rho");
  EXPECT_EQ(rho.at("y"), pqrl::dlp::to_string(y));

  // A budget that runs out: exit 3, y null in JSON, one line on stderr.
  const auto spent = run_pqrl(solve + " --method index-calculus --budget 1000 --json");
  EXPECT_EQ(spent.exit_code, 3) << spent.err;
  const auto sj = nlohmann::json::parse(spent.out);
  EXPECT_TRUE(sj.at("y").is_null());
  EXPECT_EQ(sj.at("outcome"), "budget_exhausted");
  EXPECT_THAT(spent.err, HasSubstr("budget of 1000 group operations exhausted"));
  const auto enough = run_pqrl(solve + " --method index-calculus --budget " +
                               std::to_string(j.at("work").get<std::uint64_t>()));
  EXPECT_EQ(enough.exit_code, 0) << enough.err;

  // Precompute once, reuse for other targets; a table for another g is refused.
  const auto file = std::filesystem::temp_directory_path() /
                    ("pqrl_cli_ic_" + std::to_string(::getpid()) + ".table");
  const auto pre =
      nlohmann::json::parse(run_pqrl(base + " --precompute " + file.string() + " --json").out);
  EXPECT_EQ(pre.at("file"), file.string());
  EXPECT_GT(pre.at("known_logs").get<long>(), 10);
  for (const long e : {1L, 12345L, 987654321L}) {
    const BigInt xe = group.pow(g, BigInt(e));
    const auto r = nlohmann::json::parse(run_pqrl(base + " --x " + pqrl::dlp::to_string(xe) +
                                                  " --table " + file.string() + " --json")
                                             .out);
    EXPECT_EQ(r.at("y"), std::to_string(e));
    EXPECT_EQ(r.at("method_used"), "index-calculus");
  }
  BigInt other_g = g + 1;
  while (!group.is_generator(other_g)) other_g += 1;
  expect_bad_input("dlog --p " + pqrl::dlp::to_string(p) + " --g " + pqrl::dlp::to_string(other_g) +
                       " --x 2 --table " + file.string(),
                   "is for g = " + pqrl::dlp::to_string(g));
  expect_bad_input(base + " --x 2 --table /nonexistent/pqrl.table",
                   "cannot open precomputation file");
  expect_bad_input(base, "--x is required");
  expect_bad_input(base + " --x 5 --precompute " + file.string(), "--precompute");
  expect_bad_input("dlog --p 65521 --g 17 --x 3 --method index-calculus", "index calculus needs");
  std::filesystem::remove(file);
}

}  // namespace
