// The DLP-solving agent's budget: dlp's automatic method (index calculus with its
// precomputation charged to the agent) under one budget for learning and acting, and
// the polynomial budget C·n^k of the separation experiment.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "pqrl/dlp/dlog.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
#include "pqrl/learners/agents/dlp_solver_agent.hpp"
#include "pqrl/learners/agents/evaluation.hpp"

namespace {

using pqrl::Rng;
using pqrl::dlp::BigInt;
namespace agents = pqrl::learners::agents;

struct SafeInstance {
  pqrl::dlp::Group group;
  BigInt g, s;
};

SafeInstance safe_instance(long bits, std::uint64_t seed) {
  Rng rng(seed);
  const auto prime = pqrl::dlp::random_safe_prime(bits, rng);
  pqrl::dlp::Group group(prime.p, prime.p_minus_1);
  BigInt g = group.random_generator(rng);
  BigInt s = pqrl::dlp::random_below(rng, group.order());
  return {std::move(group), std::move(g), std::move(s)};
}

// Learns from 64 states and is evaluated on 200: returns the work spent.
std::uint64_t run_agent(const SafeInstance& in, std::uint64_t budget, double* value = nullptr) {
  pqrl::envs::SlDlp env(in.group, in.g, in.s);
  agents::DlpSolverAgent agent(in.group, in.g, {budget, 64, 7});
  Rng rng(11);
  agent.learn(env, 64, rng);
  const auto evaluation = agents::evaluate_agent(agent, env, {200, 1}, rng);
  if (value != nullptr) *value = evaluation.value.mean;
  EXPECT_EQ(agent.budget(), budget);
  EXPECT_EQ(agent.describe()["max_group_operations"].get<std::uint64_t>(), budget);
  return agent.work_spent();
}

TEST(DlpSolverAgent, NeverSpendsMoreThanItsBudget) {
  // 40 bits: rho on q (no index calculus); 64 bits: index calculus, the budget
  // running out in the sieve, in the linear algebra, in the descents, or never.
  for (const long bits : {40L, 64L}) {
    const auto in = safe_instance(bits, static_cast<std::uint64_t>(bits));
    double unlimited_value = 0.0;
    const std::uint64_t needed =
        run_agent(in, std::numeric_limits<std::uint64_t>::max(), &unlimited_value);
    // Enough budget: near-optimal (64 training logs place s' within ~1/64 of N of s).
    EXPECT_GT(unlimited_value, 0.75) << bits << " bits";
    for (const double fraction : {1e-4, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0}) {
      const auto budget = static_cast<std::uint64_t>(fraction * static_cast<double>(needed));
      if (budget == 0) continue;
      const std::uint64_t spent = run_agent(in, budget);
      // The solvers stop within one bounded step past the limit they are given. Rho
      // (40 bits): one round of its 8 walks, or an exponentiation. Index calculus (64
      // bits) charges a sieve chunk (~3·10^6 here), the structured-Gauss merge (~1.2·10^7,
      // charged at once), 64 columns of the dense elimination (~9·10^6) or one descent
      // at a time: the largest step is about 1/7 of what the whole task needs.
      const std::uint64_t step = bits == 40 ? 1000 : needed / 5;
      EXPECT_LE(spent, budget + step)
          << bits << " bits, budget " << budget << " (" << fraction << " of " << needed << ")";
      // Exactly what it needed suffices (the solvers are deterministic in the budget).
      if (fraction == 1.0) {
        EXPECT_EQ(spent, needed);
      }
    }
  }
}

TEST(DlpSolverAgent, BeyondItsBudgetItActsAtChanceAndRefusesAnUnaffordableTable) {
  const auto in = safe_instance(64, 3);
  // A budget far below the estimated index-calculus build: refused at once, no work done.
  const double expected = pqrl::dlp::expected_dlog_work(in.group, in.g);
  pqrl::envs::SlDlp env(in.group, in.g, in.s);
  agents::DlpSolverAgent agent(in.group, in.g,
                               {static_cast<std::uint64_t>(expected / 10.0), 64, 1});
  Rng rng(2);
  agent.learn(env, 64, rng);
  EXPECT_EQ(agent.work_spent(), 0u);
  EXPECT_EQ(agent.describe()["index_calculus"], "beyond the budget");
  EXPECT_EQ(agent.probability_plus_one({in.g, 0}), 0.5);
}

TEST(PolynomialBudget, IsCTimesNToTheKSaturating) {
  EXPECT_EQ(agents::polynomial_budget(20000.0, 2.0, 64), 20000u * 64u * 64u);
  EXPECT_EQ(agents::polynomial_budget(1.0, 3.0, 128), 128u * 128u * 128u);
  EXPECT_EQ(agents::polynomial_budget(2.5, 0.0, 99), 2u);
  EXPECT_EQ(agents::polynomial_budget(1.0, 64.0, 4096), std::numeric_limits<std::uint64_t>::max());
  EXPECT_THROW(agents::polynomial_budget(0.0, 2.0, 64), std::invalid_argument);
  EXPECT_THROW(agents::polynomial_budget(1.0, -1.0, 64), std::invalid_argument);
}

}  // namespace
