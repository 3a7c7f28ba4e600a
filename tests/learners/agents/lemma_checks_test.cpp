// The bounds printed beside measured values and the violation flag.
#include "pqrl/learners/agents/lemma_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "pqrl/learners/agents/evaluation.hpp"

namespace {

namespace agents = pqrl::learners::agents;
using agents::AgentClass;
using agents::EnvKind;

agents::MeanCi ci(double mean, double half) { return {mean, half, mean - half, mean + half, 100}; }

const agents::BoundCheck* find(const std::vector<agents::BoundCheck>& checks,
                               const std::string& name) {
  auto it =
      std::find_if(checks.begin(), checks.end(), [&](const auto& c) { return c.name == name; });
  return it == checks.end() ? nullptr : &*it;
}

TEST(ReferenceValues, PerEnvironment) {
  EXPECT_EQ(agents::reference_values(EnvKind::sl, 0.9, 1).v_opt, 1.0);
  // H = 3, γ = 0.5: F = 1 + 0.5 + 0.25.
  EXPECT_DOUBLE_EQ(agents::reference_values(EnvKind::sl, 0.5, 3).v_opt, 1.75);
  EXPECT_DOUBLE_EQ(agents::reference_values(EnvKind::cliffwalk, 0.9, 1).v_rand, -1.0 / 1.1);
  EXPECT_EQ(agents::reference_values(EnvKind::deterministic, 1.0, 1).v_rand, 0.5);
}

TEST(LemmaChecks, QuantumSlFlagsOnlyWhenTheWholeIntervalIsBelow) {
  agents::CheckInput in;
  in.kind = EnvKind::sl;
  in.agent_class = AgentClass::quantum;
  in.value = ci(0.975, 0.01);  // interval [0.965, 0.985] straddles 0.98
  auto checks = agents::lemma_checks(in);
  ASSERT_NE(find(checks, "lemma4.quantum"), nullptr);
  EXPECT_FALSE(find(checks, "lemma4.quantum")->violated);
  in.value = ci(0.95, 0.01);
  EXPECT_TRUE(find(agents::lemma_checks(in), "lemma4.quantum")->violated);
  EXPECT_EQ(find(agents::lemma_checks(in), "lemma4.classical"), nullptr);
}

TEST(LemmaChecks, ClassicalBoundOnlyOnceItCannotMemorise) {
  agents::CheckInput in;
  in.kind = EnvKind::cliffwalk;
  in.agent_class = AgentClass::classical;
  in.gamma = 0.9;
  in.delta = 0.9;
  in.value = ci(-0.5, 0.01);
  in.coverage = 0.5;
  EXPECT_EQ(find(agents::lemma_checks(in), "lemma5.classical"), nullptr);
  in.coverage = 0.001;
  // Keep the checks alive: find() points into the vector.
  const auto checks = agents::lemma_checks(in);
  const auto* c = find(checks, "lemma5.classical");
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->bound, -1.0 / 1.1 + 0.1, 1e-15);
  EXPECT_TRUE(c->violated);
  // Outside Lemma 5's regime (δ < 0.86) there is no such claim.
  in.delta = 0.5;
  EXPECT_EQ(find(agents::lemma_checks(in), "lemma5.classical"), nullptr);
}

TEST(LemmaChecks, Eq12AndEq13BracketTheExactValue) {
  agents::CheckInput in;
  in.kind = EnvKind::cliffwalk;
  in.gamma = 0.9;
  in.delta = 0.9;
  in.value = ci(-0.5, 0.01);
  in.exact_accuracy = 0.8;
  // Eq. (12): (0.8−1)/(1−0.8·0.81) = −0.5681…; Eq. (13): −0.2/0.1 = −2.
  in.exact_value = -0.6;
  auto checks = agents::lemma_checks(in);
  EXPECT_NEAR(find(checks, "eq12.exact")->bound, -0.2 / (1 - 0.8 * 0.81), 1e-15);
  EXPECT_NEAR(find(checks, "eq13.exact")->bound, -2.0, 1e-15);
  EXPECT_FALSE(find(checks, "eq12.exact")->violated);
  in.exact_value = -0.5;  // above the upper bound: a bug somewhere, flagged
  EXPECT_TRUE(find(agents::lemma_checks(in), "eq12.exact")->violated);
}

TEST(LemmaChecks, TheExactCliffwalkValueIsJudgedWithoutInterval) {
  agents::CheckInput in;
  in.kind = EnvKind::cliffwalk;
  in.agent_class = AgentClass::quantum;
  in.gamma = 0.9;
  in.delta = 0.9;
  in.value = ci(-0.09, 0.05);  // Monte Carlo alone would not flag
  in.exact_value = -0.113;
  in.exact_accuracy = 0.99;
  const auto checks = agents::lemma_checks(in);
  EXPECT_TRUE(find(checks, "lemma5.quantum")->violated);
  EXPECT_EQ(find(checks, "lemma5.quantum")->measured, -0.113);
}

TEST(LemmaChecks, APerfectPolicyIsNotFlaggedByRounding) {
  agents::CheckInput in;
  in.kind = EnvKind::cliffwalk;
  in.gamma = 0.9;
  in.delta = 0.9;
  in.coverage = 1.0;  // a memoriser that saw every state: no classical-hardness claim
  in.value = ci(0.0, 0.0);
  in.accuracy = agents::wilson_ci95(300, 300);
  EXPECT_EQ(in.accuracy->high, 1.0);
  for (const auto& c : agents::lemma_checks(in)) EXPECT_FALSE(c.violated) << c.name;
}

TEST(LemmaChecks, DlpSolverIsJudgedByTheHardnessOfItsInstance) {
  agents::CheckInput in;
  in.kind = EnvKind::deterministic;
  in.agent_class = AgentClass::classical_dlp_solver;
  in.value = ci(1.0, 0.0);
  in.fraction_value_one = ci(1.0, 0.0);
  in.dlp_easy = true;
  in.dlp_hard = false;
  auto checks = agents::lemma_checks(in);
  EXPECT_NE(find(checks, "lemma6.dlp_solver"), nullptr);
  EXPECT_EQ(find(checks, "lemma6.classical"), nullptr);
  in.dlp_easy = false;
  in.dlp_hard = true;
  checks = agents::lemma_checks(in);
  EXPECT_EQ(find(checks, "lemma6.dlp_solver"), nullptr);
  ASSERT_NE(find(checks, "lemma6.classical"), nullptr);
  EXPECT_TRUE(
      find(checks, "lemma6.classical")->violated);  // V = 1 on a hard instance would break it
}

}  // namespace
