// Index calculus against PARI/GP's znlog (Debian's pari-gp, installed by
// scripts/setup.sh): random safe primes of 40–64 bits, many targets each, and a few targets on an
// 80-bit prime (the lattice-sieve descent at a size the other tests do not reach). PARI is
// an independent implementation, so agreement on every target is strong evidence.
// Skipped, with a message, where gp is not installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/index_calculus.hpp"
#include "pqrl/dlp/primes.hpp"

namespace {

using pqrl::dlp::BigInt;

bool have_gp() { return std::system("command -v gp > /dev/null 2>&1") == 0; }

// Runs a GP script and returns its standard output, one value per line.
std::vector<std::string> run_gp(const std::string& script) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("pqrl_ic_pari_" + std::to_string(::getpid()) + ".gp");
  std::ofstream(path) << script << "\nquit\n";
  const std::string command = "gp -q -f --default parisize=64000000 < " + path.string();
  FILE* pipe = ::popen(command.c_str(), "r");
  std::vector<std::string> lines;
  if (pipe == nullptr) return lines;
  std::string line;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) {
    line += buffer;
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      if (!line.empty()) lines.push_back(line);
      line.clear();
    }
  }
  ::pclose(pipe);
  std::filesystem::remove(path);
  return lines;
}

// Our logs with a fresh table for `primes` random safe primes of each size against
// znlog on `targets` uniform targets each.
void expect_znlog_agreement(std::uint64_t seed, std::initializer_list<long> sizes, int primes,
                            int targets) {
  pqrl::Rng rng(seed);
  for (const long bits : sizes) {
    for (int prime = 0; prime < primes; ++prime) {
      const auto safe = pqrl::dlp::random_safe_prime(bits, rng);
      const pqrl::dlp::Group group(safe.p, safe.p_minus_1);
      const BigInt g = group.random_generator(rng);
      pqrl::dlp::IndexCalculusOptions options;
      options.min_part_bits = 10;
      options.seed = static_cast<std::uint64_t>(bits + prime);
      const auto table = pqrl::dlp::IndexCalculusTable::build(group, g, options);
      pqrl::dlp::DlogOptions with_table;
      with_table.table = &table;
      std::ostringstream script;
      script << "p = " << group.p() << "; g = Mod(" << g << ", p);\n";
      std::vector<BigInt> ours;
      for (int i = 0; i < targets; ++i) {
        // Uniform targets, not planted logs: the truth comes from PARI alone.
        const BigInt x = pqrl::dlp::random_below(rng, group.p() - 1) + 1;
        with_table.seed = static_cast<std::uint64_t>(i);
        const auto result = pqrl::dlp::solve_dlog(group, g, x, with_table);
        ASSERT_TRUE(result.y.has_value());
        ours.push_back(*result.y);
        script << "print(znlog(Mod(" << x << ", p), g));\n";
      }
      const std::vector<std::string> pari = run_gp(script.str());
      ASSERT_EQ(pari.size(), ours.size()) << "gp output for p = " << group.p();
      for (int i = 0; i < targets; ++i) {
        EXPECT_EQ(pqrl::dlp::to_string(ours[i]), pari[i])
            << "p = " << group.p() << ", target " << i;
      }
    }
  }
}

// Split in several tests (PARI spends ~5 s CPU on the 25 logs of one 64-bit prime)
// so each stays short on a loaded machine.
TEST(IndexCalculusPari, MatchesZnlogOnRandomSafePrimesOf40And48Bits) {
  if (!have_gp()) GTEST_SKIP() << "PARI/GP (gp) is not installed; run scripts/setup.sh";
  expect_znlog_agreement(2015, {40L, 48L}, 2, 25);
}

TEST(IndexCalculusPari, MatchesZnlogOnRandomSafePrimesOf56Bits) {
  if (!have_gp()) GTEST_SKIP() << "PARI/GP (gp) is not installed; run scripts/setup.sh";
  expect_znlog_agreement(2056, {56L}, 2, 25);
}

TEST(IndexCalculusPari, MatchesZnlogOnARandomSafePrimeOf64Bits) {
  if (!have_gp()) GTEST_SKIP() << "PARI/GP (gp) is not installed; run scripts/setup.sh";
  expect_znlog_agreement(2064, {64L}, 1, 25);
}

TEST(IndexCalculusPari, MatchesZnlogOnASecondRandomSafePrimeOf64Bits) {
  if (!have_gp()) GTEST_SKIP() << "PARI/GP (gp) is not installed; run scripts/setup.sh";
  expect_znlog_agreement(2065, {64L}, 1, 25);
}

// The lattice-sieve descent well above the sizes of the build tests: PARI needs
// ~1 s CPU per 80-bit znlog, so a few targets.
TEST(IndexCalculusPari, MatchesZnlogOnA80BitSafePrime) {
  if (!have_gp()) GTEST_SKIP() << "PARI/GP (gp) is not installed; run scripts/setup.sh";
  expect_znlog_agreement(2080, {80L}, 1, 3);
}

}  // namespace
