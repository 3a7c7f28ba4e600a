#include "pqrl/learners/agents/lemma_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "pqrl/envs/dlp/cliffwalk_value.hpp"

namespace pqrl::learners::agents {

double sl_horizon_factor(double gamma, int horizon) {
  double factor = 0.0, discount = 1.0;
  for (int t = 0; t < horizon; ++t) {
    factor += discount;
    discount *= gamma;
  }
  return factor;
}

ReferenceValues reference_values(EnvKind kind, double gamma, int sl_horizon) {
  switch (kind) {
    case EnvKind::sl:
      return {0.0, sl_horizon_factor(gamma, sl_horizon)};
    case EnvKind::cliffwalk:
      return {envs::cliffwalk_random_value(gamma), 0.0};
    case EnvKind::deterministic:
      return {0.5, 1.0};
  }
  return {};
}

namespace {

// Violations need a margin beyond rounding: a perfect policy's Wilson interval ends at
// 1 − 1e-17, whose Eq. (12) bound is −1e-17 < 0 = its value.
constexpr double rounding = 1e-12;

BoundCheck lower(std::string name, std::string statement, double bound, double measured,
                 double high) {
  return {std::move(name), std::move(statement), bound, true, measured, high < bound - rounding};
}
BoundCheck upper(std::string name, std::string statement, double bound, double measured,
                 double low) {
  return {std::move(name), std::move(statement), bound, false, measured, low > bound + rounding};
}

}  // namespace

std::vector<BoundCheck> lemma_checks(const CheckInput& in) {
  std::vector<BoundCheck> checks;
  const ReferenceValues ref = reference_values(in.kind, in.gamma, in.sl_horizon);
  const bool quantum = in.agent_class == AgentClass::quantum;
  const bool solver = in.agent_class == AgentClass::classical_dlp_solver;
  const bool solver_easy = solver && in.dlp_easy;
  const bool classical_hard = in.coverage <= 0.01 && (in.agent_class == AgentClass::classical ||
                                                      (solver && in.dlp_hard && !in.dlp_easy));
  const double v = in.value.mean;
  const char* who = quantum ? "quantum" : "dlp_solver";

  switch (in.kind) {
    case EnvKind::sl: {
      const double f = sl_horizon_factor(in.gamma, in.sl_horizon);
      if (quantum || solver_easy) {
        checks.push_back(lower(fmt::format("lemma4.{}", who),
                               fmt::format("V >= 0.98*F = {:.4g}", 0.98 * f), 0.98 * f, v,
                               in.value.high));
      }
      if (classical_hard) {
        checks.push_back(upper("lemma4.classical",
                               fmt::format("V <= V_rand + 0.1*F = {:.4g} (operational 1/poly(n))",
                                           ref.v_rand + 0.1 * f),
                               ref.v_rand + 0.1 * f, v, in.value.low));
      }
      break;
    }
    case EnvKind::cliffwalk: {
      const bool lemma_regime = in.delta >= 0.86 && in.gamma <= 0.9;
      // Where the exact Eq. (11) value is known it is the measurement (no interval).
      const double measured = in.exact_value.value_or(v);
      const double high = in.exact_value.value_or(in.value.high);
      const double low = in.exact_value.value_or(in.value.low);
      if ((quantum || solver_easy) && lemma_regime) {
        checks.push_back(lower(fmt::format("lemma5.{}", who), "V >= V_opt - 0.1 = -0.1",
                               ref.v_opt - 0.1, measured, high));
      }
      if (classical_hard && lemma_regime) {
        checks.push_back(upper("lemma5.classical",
                               fmt::format("V <= V_rand + 0.1 = {:.4g}", ref.v_rand + 0.1),
                               ref.v_rand + 0.1, measured, low));
      }
      if (in.gamma < 1.0) {
        if (in.exact_value && in.exact_accuracy) {
          const double acc = *in.exact_accuracy;
          const double u = envs::cliffwalk_upper_bound(acc, in.gamma, in.delta);
          const double l = envs::cliffwalk_lower_bound(acc, in.gamma);
          // Exact values: a violation beyond rounding is a bug, not noise.
          checks.push_back(upper("eq12.exact",
                                 fmt::format("V_exact <= (Acc-1)/(1-Acc*g*d) = {:.6g}", u), u,
                                 *in.exact_value, *in.exact_value - 1e-9));  // solver round-off
          checks.push_back(lower("eq13.exact", fmt::format("V_exact >= (Acc-1)/(1-g) = {:.6g}", l),
                                 l, *in.exact_value, *in.exact_value + 1e-9));
        }
        if (in.accuracy) {
          // Both bounds increase with Acc: compare with the bound at the interval's far end.
          const double u = envs::cliffwalk_upper_bound(in.accuracy->high, in.gamma, in.delta);
          const double l = envs::cliffwalk_lower_bound(in.accuracy->low, in.gamma);
          checks.push_back(
              upper("eq12",
                    fmt::format("V <= (Acc-1)/(1-Acc*g*d) = {:.4g} at Acc = {:.4g}",
                                envs::cliffwalk_upper_bound(in.accuracy->mean, in.gamma, in.delta),
                                in.accuracy->mean),
                    u, v, in.value.low));
          checks.push_back(
              lower("eq13",
                    fmt::format("V >= (Acc-1)/(1-g) = {:.4g} at Acc = {:.4g}",
                                envs::cliffwalk_lower_bound(in.accuracy->mean, in.gamma),
                                in.accuracy->mean),
                    l, v, in.value.high));
        }
      }
      break;
    }
    case EnvKind::deterministic: {
      if ((quantum || solver_easy) && in.fraction_value_one) {
        checks.push_back(lower(fmt::format("lemma6.{}", who), "P[V = 1] >= 0.98 over instances",
                               0.98, in.fraction_value_one->mean, in.fraction_value_one->high));
      }
      if (classical_hard) {
        checks.push_back(upper("lemma6.classical", "V <= 1/2 + 0.1 (operational 1/poly(n))", 0.6, v,
                               in.value.low));
      }
      break;
    }
  }
  return checks;
}

}  // namespace pqrl::learners::agents
