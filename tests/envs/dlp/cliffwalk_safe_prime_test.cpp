// Cliffwalk-DLP on safe primes: the environment labels its deterministic moves through
// its own index-calculus precomputation (envs/dlp/dlog_precomputation.hpp), cached on
// disk. The labels are checked against PARI/GP's znlog (an independent implementation;
// Debian's pari-gp, installed by scripts/setup.sh); skipped with a message without gp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "pqrl/envs/dlp/dlog_precomputation.hpp"
#include "tests/envs/dlp/dlp_test_groups.hpp"

namespace {

using pqrl::dlp::BigInt;
using pqrl::envs::action_of_label;
using pqrl::envs::CliffwalkDlp;
using pqrl::envs::CliffwalkDlpConfig;

bool have_gp() { return std::system("command -v gp > /dev/null 2>&1") == 0; }

// Runs a GP script and returns its standard output, one value per line.
std::vector<std::string> run_gp(const std::string& script) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("pqrl_cliffwalk_pari_" + std::to_string(::getpid()) + ".gp");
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

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pqrl_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(CliffwalkDlpSafePrime, LabelsEveryVisitedStateOfA64BitSafePrimeAsPariZnlog) {
  if (!have_gp()) GTEST_SKIP() << "gp (pari-gp) not installed";
  const auto G = pqrl::testing::safe_group(64, 21);
  ASSERT_EQ(NTL::NumBits(G.group.p()), 64);
  ASSERT_TRUE(pqrl::envs::needs_dlog_precomputation(G.group, G.g));
  pqrl::Rng rng(5);
  const BigInt s = pqrl::dlp::random_below(rng, G.group.order());
  const pqrl::dlp::Concept concept_of_s(G.group, G.g, s);
  const auto cache = fresh_dir("cliffwalk_cache");
  CliffwalkDlpConfig config;
  config.delta = 0.5;  // moves (solved by the environment) and slips (sampled) alike
  config.precomputation = std::make_shared<const pqrl::envs::DlogPrecomputation>(
      pqrl::envs::cached_dlog_precomputation(G.group, G.g, cache));
  CliffwalkDlp env(G.group, G.g, s, config);
  // Walk with the environment's own labels (its record) as the policy: every step must
  // give reward 0, and every state's log must be PARI's.
  std::vector<BigInt> states, logs;
  for (int episode = 0; episode < 2; ++episode) {
    auto obs = env.reset(static_cast<std::uint64_t>(100 + episode));
    for (int t = 0; t < 30; ++t) {
      const auto y = pqrl::envs::SimulationOracleAccess::recorded_log(env, obs.x);
      ASSERT_TRUE(y.has_value());
      states.push_back(obs.x);
      logs.push_back(*y);
      const auto step = env.step(action_of_label(concept_of_s.label_of_log(*y)));
      ASSERT_EQ(step.reward, 0.0) << "state " << obs.x;
      obs = step.observation;
    }
  }
  EXPECT_GE(env.solved_logs(), 15u);  // about half the 60 steps were deterministic moves
  EXPECT_GT(env.labelling_work(), 0u);
  std::ostringstream script;
  script << "p = " << G.group.p() << "; g = Mod(" << G.g << ", p);\n";
  for (const auto& x : states) script << "print(znlog(Mod(" << x << ", p), g));\n";
  const auto pari = run_gp(script.str());
  ASSERT_EQ(pari.size(), states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    const BigInt truth = NTL::conv<BigInt>(pari[i].c_str());
    EXPECT_EQ(logs[i], truth) << "state " << states[i];
    // The label the reward confirmed is f_s of PARI's log.
    EXPECT_EQ(concept_of_s.label_of_log(truth), concept_of_s.label_of_log(logs[i]));
  }
  std::filesystem::remove_all(cache);
}

TEST(DlogPrecomputation, BuiltOnceCachedOnDiskAndRebuiltWhenTheFileIsBad) {
  const auto G = pqrl::testing::safe_group(48, 3);
  const auto cache = fresh_dir("ic_cache");
  const auto first = pqrl::envs::cached_dlog_precomputation(G.group, G.g, cache);
  EXPECT_FALSE(first.cost.from_cache);
  EXPECT_GT(first.cost.work, 0u);
  const auto file = cache / pqrl::envs::dlog_precomputation_file_name(G.group, G.g);
  ASSERT_EQ(first.cost.file, file);
  ASSERT_TRUE(std::filesystem::is_regular_file(file));
  // Loaded again: the same table and the recorded cost of its build.
  const auto second = pqrl::envs::cached_dlog_precomputation(G.group, G.g, cache);
  EXPECT_TRUE(second.cost.from_cache);
  EXPECT_EQ(second.cost.work, first.cost.work);
  EXPECT_EQ(second.cost.known_primes, first.cost.known_primes);
  // A torn file is built again and replaced, never used.
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  const auto third = pqrl::envs::cached_dlog_precomputation(G.group, G.g, cache);
  EXPECT_FALSE(third.cost.from_cache);
  EXPECT_EQ(third.cost.work, first.cost.work);
  EXPECT_TRUE(pqrl::envs::cached_dlog_precomputation(G.group, G.g, cache).cost.from_cache);
  // Smooth p − 1 needs none.
  const auto smooth = pqrl::testing::smooth_group(64, 1);
  EXPECT_FALSE(pqrl::envs::needs_dlog_precomputation(smooth.group, smooth.g));
  EXPECT_THROW(pqrl::envs::cached_dlog_precomputation(smooth.group, smooth.g, cache),
               std::domain_error);
  std::filesystem::remove_all(cache);
}

}  // namespace
