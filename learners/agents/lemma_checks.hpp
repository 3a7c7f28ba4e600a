#pragma once
/// \file
/// The reference values and bounds of Lemmas 4–6 (and Eqs. 12–13 of Appendix H)
/// that the separation experiment prints beside each measured value, and the flag
/// raised where a measured value breaks a bound it should respect.
///
/// A bound is *violated* only when the whole 95% interval of the measurement lies on
/// the wrong side of it (so a flag is evidence, not noise); where the exact Eq. (11)
/// value is known (Cliffwalk at small p), the exact value itself is compared. Which bounds apply:
///  - every agent in Cliffwalk-DLP: V ≤ Eq. (12)(Acc) and V ≥ Eq. (13)(Acc), from the
///    agent's own accuracy (these hold for any policy);
///  - quantum agents: Lemma 4 (SL: V ≥ 0.98·F, F = Σ_{t<H} γ^t), Lemma 5 (Cliffwalk,
///    δ ∈ [0.86, 1], γ ≤ 0.9: V ≥ V_opt − 0.1), Lemma 6 (Deterministic: V = 1 in at
///    least 0.98 of the instances);
///  - classical agents once they cannot memorise (coverage = states they can see /
///    (p − 1) ≤ 1%) and the DLP is hard for them: Lemma 5's V ≤ V_rand + 0.1; for SL
///    and Deterministic the lemmas bound the advantage by 1/poly(n), for which we use
///    the operational threshold V ≤ V_rand + 0.1·F (SL) and V ≤ 1/2 + 0.1
///    (Deterministic), stated as such in the output.
/// The Appendix H formulas themselves are envs/dlp/cliffwalk_value.hpp's.

#include <optional>
#include <string>
#include <vector>

#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/agents/evaluation.hpp"

namespace pqrl::learners::agents {

/// F = Σ_{t<H} γ^t, the factor by which H-step SL-DLP values scale (Lemma 4's note).
double sl_horizon_factor(double gamma, int horizon);

/// V_rand and V_opt of an environment.
struct ReferenceValues {
  double v_rand = 0.0;
  double v_opt = 0.0;
};
/// SL: (0, F); Cliffwalk: (−1/(2−γ), 0); Deterministic: (1/2, 1).
ReferenceValues reference_values(EnvKind kind, double gamma, int sl_horizon);

/// Whether an agent is one of the simulated quantum agents or a classical one, and
/// whether the DLP of this instance is within a classical agent's reach.
enum class AgentClass { quantum, classical, classical_dlp_solver };

/// What the checks need to know about one cell.
struct CheckInput {
  EnvKind kind = EnvKind::sl;
  AgentClass agent_class = AgentClass::classical;
  double gamma = 0.9;
  double delta = 0.9;  // Cliffwalk slip probability
  int sl_horizon = 1;
  /// Fraction of the p − 1 states a classical agent can have seen (≥ 0).
  double coverage = 0.0;
  /// True when discrete logs of this instance are far beyond the DLP-solving agent's
  /// budget (safe prime, expected rho work ≥ 8× the budget): the classical-hardness
  /// bounds apply to it too.
  bool dlp_hard = true;
  /// True when they are far within it (smooth p − 1, or expected work ≤ budget/8):
  /// the DLP solver is then expected to reach the quantum agents' values. Neither
  /// flag in between (no check for the DLP solver there).
  bool dlp_easy = false;
  MeanCi value;
  std::optional<MeanCi> accuracy;
  std::optional<double> exact_value;
  std::optional<double> exact_accuracy;
  /// Deterministic-DLP: instances whose exact value π(f*(x_k)|T, x_k) is 1, out of all.
  std::optional<MeanCi> fraction_value_one;
};

/// One bound printed beside a measurement.
struct BoundCheck {
  /// Short id, e.g. "lemma5.quantum", "eq12", "eq13".
  std::string name;
  /// The inequality as the paper states it, with the numbers filled in.
  std::string statement;
  /// The bound's value.
  double bound = 0.0;
  /// True for a lower bound (measured ≥ bound), false for an upper bound.
  bool lower = true;
  /// The measured quantity's value (mean or exact) it is compared with.
  double measured = 0.0;
  /// True when the measurement's interval lies entirely on the wrong side.
  bool violated = false;
};

/// The checks that apply to `input` (see the file comment).
std::vector<BoundCheck> lemma_checks(const CheckInput& input);

}  // namespace pqrl::learners::agents
