#pragma once
/// \file
/// The parameter arithmetic of Theorem 2 (Appendix K of Jerbi et al. 2021) and of
/// the two lemmas and the corollary it is built from, with the conditions checked
/// jointly, and a second, empirically validated parameter set where the theorem's
/// own conditions cannot all hold at once.
///
/// Notation: n = ceil(log2(p-1)) bits, training set |X| = n^c, Δ = 2^{k+1}/(p-1)
/// with k = floor(n - t·log2 n), R circuit evaluations (shots) per inner product,
/// ε the accuracy (or distance) target, δ the failure probability. log_n is the
/// logarithm in base n, log the natural logarithm.
///
/// What the joint check finds (see learners/svm/README.md): Lemma 7's proof needs
/// t ≥ 3c (really t ≥ 2c + log_n(8/δ), from n^{2c}·Δ/2 ≤ δ/4), while the theorem
/// applies Lemma 8 at distance ε' = n^{-t}, which needs n^c ≥ log(δ/2)/log(1-2n^{-t})
/// ≈ n^t·log(2/δ)/2, i.e. c ≳ t. Both cannot hold for any n, ε, δ: the theorem's
/// statement replaces t ≥ 3c by t ≥ 3·log_n(8/δ), which only bounds t by the first
/// of the two lower bounds on c. The calculator reports this, names the binding
/// pair, and proposes a parameter set that does meet Pr(Acc ≥ 1-ε) ≥ 1-δ (shown by
/// Monte Carlo in tests/learners/svm/theorem2_accuracy_test.cpp).

#include <cstdint>
#include <string>
#include <vector>

namespace pqrl::learners::svm {

/// Inputs of the calculator: n bits, accuracy target ε ∈ (0, 1/2), failure δ ∈ (0, 1).
struct Theorem2Input {
  long n = 16;
  double epsilon = 0.05;
  double delta = 0.1;
};

/// One named condition of a lemma or of the theorem, evaluated at given (c, t, R).
struct Condition {
  /// Short name, e.g. "lemma7.t>=3c".
  std::string name;
  /// The condition as written, e.g. "t >= 3c".
  std::string statement;
  /// Left- and right-hand side as numbers (lhs >= rhs means it holds).
  double lhs = 0.0;
  double rhs = 0.0;
  bool holds = false;
};

/// Parameters (c, t, R, |X|, k, Δ) and the conditions evaluated at them.
struct ParameterSet {
  /// Exponent c of the training-set size n^c.
  double c = 0.0;
  /// Exponent t of Δ ≈ 2n^{-t} (k = floor(n - t·log2 n)).
  double t = 0.0;
  /// Training-set size ceil(n^c) (as a double: it may exceed 2^64).
  double train_size = 0.0;
  /// Circuit evaluations per inner product (a double: it may exceed 2^64).
  double shots = 0.0;
  /// k = floor(n - t·log2 n); may be < 1, in which case `valid_k` is false.
  long k = 0;
  bool valid_k = false;
  /// Δ = 2^{k+1}/(p-1) for the extreme p-1 with n bits: p-1 = 2^n gives delta_min,
  /// p-1 = 2^{n-1}+1 gives (just below) delta_max.
  double delta_min = 0.0;
  double delta_max = 0.0;
  /// Every condition the corresponding statement (or its proof) relies on.
  std::vector<Condition> conditions;
  /// True iff every entry of `conditions` holds and k ≥ 1.
  bool all_hold = false;
};

/// Lemma 7 at its smallest admissible parameters: c = log_n(8/δ), t = 3c,
/// R = 4n^{2(t+c)}/δ. Throws std::invalid_argument for a bad input (naming it).
ParameterSet lemma7(const Theorem2Input& in);

/// Lemma 8 for distance target ε (= in.epsilon): c = log_n(log(δ/2)/log(1-2ε)),
/// train_size = ceil(log(δ/2)/log(1-2ε)); t and R are not constrained (left 0).
ParameterSet lemma8(const Theorem2Input& in);

/// Corollary 1 for distance target ε: c = max(Lemma 7's, Lemma 8's), t = 3c,
/// R = 4n^{2(t+c)}/δ; all its conditions hold by construction.
ParameterSet corollary1(const Theorem2Input& in);

/// Theorem 2 as stated: t = max{3 log_n(8/δ), log_n(16/ε)},
/// c = max{log_n(8/δ), log_n(log(δ/2)/log(1-2n^{-t}))}, R = max{4n^{2(t+c)}/δ, 128/ε³};
/// conditions are the statement's own plus those its proof uses (Lemma 7's t ≥ 3c
/// and the union bound n^{2c}Δ/2 ≤ δ/4, Δ ≤ ε/4, 4/(Δ²R) ≤ ε/2, k ≥ 1).
ParameterSet theorem2_as_stated(const Theorem2Input& in);

/// The parameter set we propose where the theorem's cannot hold: k the largest
/// with Δ_max ≤ ε/2 (boundary error ≤ Δ/2 ≤ ε/4), distance target ε/4 for the
/// argmin (Lemma 8's count, times 4 for the argmin's own fluctuation), and
/// R = ceil(16/(Δ_min²·ε)) so that Chebyshev bounds each point's noise error by ε/4.
/// Its conditions are the ones this derivation uses; the claim Pr(Acc ≥ 1-ε) ≥ 1-δ
/// is checked by Monte Carlo in the tests, not proven.
ParameterSet proposed(const Theorem2Input& in);

/// Everything the `pqrl theorem2` command reports.
struct Theorem2Report {
  Theorem2Input input;
  ParameterSet lemma7;
  ParameterSet lemma8;
  ParameterSet corollary1;
  ParameterSet theorem;
  /// True iff some t > 0 makes Lemma 7 (t ≥ 3c, c ≥ log_n(8/δ)) and Lemma 8 at
  /// ε' = n^{-t} hold together with k ≥ 1 (searched on a fine grid of t).
  bool jointly_satisfiable = false;
  /// The condition(s) that make the theorem's conditions fail together.
  std::string binding;
  /// Human-readable explanation of the verdict.
  std::string explanation;
  ParameterSet proposed;
};

/// Runs all of the above for one input; throws std::invalid_argument for a bad input.
Theorem2Report theorem2_report(const Theorem2Input& in);

/// Base-n logarithm ln(x)/ln(n) (n ≥ 2).
double log_base(double n, double x);

}  // namespace pqrl::learners::svm
