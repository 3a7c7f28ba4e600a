#include "pqrl/learners/svm/theorem2.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pqrl::learners::svm {

namespace {

void validate(const Theorem2Input& in, const char* function) {
  if (in.n < 2) throw std::invalid_argument(fmt::format("{}: n {} < 2", function, in.n));
  if (!(in.epsilon > 0.0 && in.epsilon < 0.5)) {
    throw std::invalid_argument(
        fmt::format("{}: epsilon {} outside (0, 0.5)", function, in.epsilon));
  }
  if (!(in.delta > 0.0 && in.delta < 1.0)) {
    throw std::invalid_argument(fmt::format("{}: delta {} outside (0, 1)", function, in.delta));
  }
}

Condition make(std::string name, std::string statement, double lhs, double rhs) {
  // A relative slack of 1e-12 so that a bound set exactly to its minimum counts as met
  // despite rounding in the exponentials.
  const bool holds = lhs >= rhs - 1e-12 * std::max(1.0, std::fabs(rhs));
  return Condition{std::move(name), std::move(statement), lhs, rhs, holds};
}

// k = floor(n - t·log2 n) and the range of Δ = 2^{k+1}/(p-1) over n-bit p-1.
void fill_k(ParameterSet& set, long n, double t) {
  const double raw = static_cast<double>(n) - t * std::log2(static_cast<double>(n));
  set.k = static_cast<long>(std::floor(raw + 1e-12));
  set.valid_k = set.k >= 1 && set.k <= n - 2;
  // p-1 ∈ (2^{n-1}, 2^n]: Δ ∈ [2^{k+1-n}, 2^{k+2-n}).
  set.delta_min = std::ldexp(1.0, static_cast<int>(set.k + 1 - n));
  set.delta_max = std::ldexp(1.0, static_cast<int>(set.k + 2 - n));
}

void finish(ParameterSet& set) {
  set.all_hold = set.valid_k;
  for (const auto& c : set.conditions) set.all_hold = set.all_hold && c.holds;
}

// log(δ/2)/log(1-2x): the number of i.i.d. uniform points that puts one within x
// of s (in units of p-1) with probability ≥ 1 - δ/2 (Lemma 8). +∞ when 2x ≥ 1.
double lemma8_count(double x, double delta) {
  if (2.0 * x >= 1.0) return 1.0;
  return std::log(delta / 2.0) / std::log1p(-2.0 * x);
}

// The Lemma 7 conditions at (c, t, R): the stated ones and the union bound its proof needs.
void add_lemma7_conditions(ParameterSet& set, double n, double delta) {
  set.conditions.push_back(
      make("lemma7.c>=log_n(8/delta)", "c >= log_n(8/delta)", set.c, log_base(n, 8.0 / delta)));
  set.conditions.push_back(make("lemma7.t>=3c", "t >= 3c", set.t, 3.0 * set.c));
  set.conditions.push_back(make("lemma7.R>=4n^(2(t+c))/delta", "R >= 4 n^(2(t+c)) / delta",
                                set.shots, 4.0 * std::pow(n, 2.0 * (set.t + set.c)) / delta));
  // The first union bound of the proof: n^{2c} Δ/2 ≤ δ/4 with Δ ≤ 4n^{-t}.
  set.conditions.push_back(make("lemma7.union_bound", "delta/4 >= n^(2c) * 4 n^(-t) / 2",
                                delta / 4.0, 2.0 * std::pow(n, 2.0 * set.c - set.t)));
}

}  // namespace

double log_base(double n, double x) { return std::log(x) / std::log(n); }

ParameterSet lemma7(const Theorem2Input& in) {
  validate(in, "lemma7");
  const double n = static_cast<double>(in.n);
  ParameterSet set;
  set.c = log_base(n, 8.0 / in.delta);
  set.t = 3.0 * set.c;
  set.train_size = std::ceil(std::pow(n, set.c) - 1e-9);
  set.shots = 4.0 * std::pow(n, 2.0 * (set.t + set.c)) / in.delta;
  fill_k(set, in.n, set.t);
  add_lemma7_conditions(set, n, in.delta);
  finish(set);
  return set;
}

ParameterSet lemma8(const Theorem2Input& in) {
  validate(in, "lemma8");
  const double n = static_cast<double>(in.n);
  ParameterSet set;
  const double count = lemma8_count(in.epsilon, in.delta);
  set.c = log_base(n, count);
  set.train_size = std::ceil(count - 1e-9);
  set.conditions.push_back(make("lemma8.n^c>=log(delta/2)/log(1-2eps)",
                                "n^c >= log(delta/2) / log(1 - 2 eps)", std::pow(n, set.c), count));
  set.valid_k = true;  // Lemma 8 does not involve k.
  finish(set);
  return set;
}

ParameterSet corollary1(const Theorem2Input& in) {
  validate(in, "corollary1");
  const double n = static_cast<double>(in.n);
  ParameterSet set;
  const double count = lemma8_count(in.epsilon, in.delta);
  set.c = std::max(log_base(n, 8.0 / in.delta), log_base(n, count));
  set.t = 3.0 * set.c;
  set.train_size = std::ceil(std::pow(n, set.c) - 1e-9);
  set.shots = 4.0 * std::pow(n, 2.0 * (set.t + set.c)) / in.delta;
  fill_k(set, in.n, set.t);
  add_lemma7_conditions(set, n, in.delta);
  set.conditions.push_back(make("lemma8.n^c>=log(delta/2)/log(1-2eps)",
                                "n^c >= log(delta/2) / log(1 - 2 eps)", std::pow(n, set.c), count));
  finish(set);
  return set;
}

ParameterSet theorem2_as_stated(const Theorem2Input& in) {
  validate(in, "theorem2_as_stated");
  const double n = static_cast<double>(in.n);
  const double eps = in.epsilon;
  const double delta = in.delta;
  ParameterSet set;
  set.t = std::max(3.0 * log_base(n, 8.0 / delta), log_base(n, 16.0 / eps));
  const double count = lemma8_count(std::pow(n, -set.t), delta);
  set.c = std::max(log_base(n, 8.0 / delta), log_base(n, count));
  set.train_size = std::ceil(std::pow(n, set.c) - 1e-9);
  set.shots = std::max(4.0 * std::pow(n, 2.0 * (set.t + set.c)) / delta, 128.0 / (eps * eps * eps));
  fill_k(set, in.n, set.t);
  // The statement's own conditions (met by construction).
  set.conditions.push_back(make("theorem2.t>=max", "t >= max{3 log_n(8/delta), log_n(16/eps)}",
                                set.t,
                                std::max(3.0 * log_base(n, 8.0 / delta), log_base(n, 16.0 / eps))));
  set.conditions.push_back(make("theorem2.c>=max",
                                "c >= max{log_n(8/delta), log_n(log(delta/2)/log(1-2n^-t))}", set.c,
                                std::max(log_base(n, 8.0 / delta), log_base(n, count))));
  set.conditions.push_back(
      make("theorem2.R>=max", "R >= max{4 n^(2(t+c))/delta, 128/eps^3}", set.shots,
           std::max(4.0 * std::pow(n, 2.0 * (set.t + set.c)) / delta, 128.0 / (eps * eps * eps))));
  // What the proof uses on top: Lemma 7 at these (c, t, R) ...
  add_lemma7_conditions(set, n, delta);
  // ... Lemma 8 at ε' = n^{-t} (so that |s'-s| ≤ Δ/2 (p-1)) ...
  set.conditions.push_back(make("lemma8.at_eps'=n^-t", "n^c >= log(delta/2) / log(1 - 2 n^-t)",
                                std::pow(n, set.c), count));
  // ... and the accuracy inequalities of the last step: Δ ≤ 4n^{-t} ≤ ε/4, 4/(Δ²R) ≤ ε/2.
  set.conditions.push_back(
      make("theorem2.Delta<=eps/4", "eps/4 >= Delta_max", eps / 4.0, set.delta_max));
  set.conditions.push_back(make("theorem2.noise<=eps/2", "eps/2 >= 4 / (Delta_min^2 R)", eps / 2.0,
                                4.0 / (set.delta_min * set.delta_min * set.shots)));
  finish(set);
  return set;
}

ParameterSet proposed(const Theorem2Input& in) {
  validate(in, "proposed");
  const double n = static_cast<double>(in.n);
  const double eps = in.epsilon;
  ParameterSet set;
  // Largest k with Δ_max = 2^{k+2-n} ≤ ε/2.
  set.k = static_cast<long>(std::floor(static_cast<double>(in.n) - 3.0 + std::log2(eps) + 1e-12));
  set.valid_k = set.k >= 1 && set.k <= in.n - 2;
  set.t = (n - static_cast<double>(set.k)) / std::log2(n);
  set.delta_min = std::ldexp(1.0, static_cast<int>(set.k + 1 - in.n));
  set.delta_max = std::ldexp(1.0, static_cast<int>(set.k + 2 - in.n));
  // Distance target ε/4: one training point lands within ε/4 of s w.p. ≥ 1 - δ/2;
  // the factor 4 gives the argmin room for its own fluctuation around that point.
  const double count = 4.0 * std::ceil(lemma8_count(eps / 4.0, in.delta) - 1e-9);
  set.train_size = count;
  set.c = log_base(n, count);
  set.shots = std::ceil(16.0 / (set.delta_min * set.delta_min * eps));
  set.conditions.push_back(
      make("proposed.boundary<=eps/4", "eps/4 >= Delta_max/2", eps / 4.0, set.delta_max / 2.0));
  set.conditions.push_back(make("proposed.noise<=eps/4", "eps/4 >= 4 / (Delta_min^2 R)", eps / 4.0,
                                4.0 / (set.delta_min * set.delta_min * set.shots)));
  set.conditions.push_back(make("proposed.distance", "n^c >= 4 log(delta/2) / log(1 - eps/2)",
                                count, 4.0 * lemma8_count(eps / 4.0, in.delta)));
  finish(set);
  return set;
}

Theorem2Report theorem2_report(const Theorem2Input& in) {
  validate(in, "theorem2_report");
  Theorem2Report report;
  report.input = in;
  report.lemma7 = lemma7(in);
  report.lemma8 = lemma8(in);
  report.corollary1 = corollary1(in);
  report.theorem = theorem2_as_stated(in);
  report.proposed = proposed(in);

  // Joint feasibility of what the proof needs: some t with k ≥ 1 and
  // max{log_n(8/δ), log_n(Lemma 8 count at n^{-t})} ≤ t/3.
  const double n = static_cast<double>(in.n);
  const double t_max = (n - 1.0) / std::log2(n);  // k ≥ 1
  bool feasible = false;
  double best_gap = -1e300;  // max over t of t/3 - c_low(t), for the explanation
  double best_t = 0.0;
  for (int i = 1; i <= 100000; ++i) {
    const double t = t_max * i / 100000.0;
    if (2.0 * std::pow(n, -t) >= 1.0) continue;
    const double c_low =
        std::max(log_base(n, 8.0 / in.delta), log_base(n, lemma8_count(std::pow(n, -t), in.delta)));
    const double gap = t / 3.0 - c_low;
    if (gap > best_gap) {
      best_gap = gap;
      best_t = t;
    }
    if (gap >= 0.0) feasible = true;
  }
  report.jointly_satisfiable = feasible;

  std::vector<std::string> violated;
  for (const auto& c : report.theorem.conditions) {
    if (!c.holds) violated.push_back(c.name);
  }
  if (!report.theorem.valid_k) violated.push_back("k>=1");
  if (feasible) {
    report.binding = violated.empty() ? "none" : fmt::format("{}", fmt::join(violated, ", "));
    report.explanation =
        "the conditions of Lemma 7 and of Lemma 8 at eps' = n^-t can hold together";
  } else {
    report.binding = "lemma7.t>=3c with lemma8.at_eps'=n^-t";
    report.explanation = fmt::format(
        "Theorem 2 applies Lemma 8 at eps' = n^-t, which needs n^c >= log(delta/2)/log(1-2n^-t) ~ "
        "n^t log(2/delta)/2, "
        "i.e. c >~ t, while Lemma 7 needs t >= 3c; no t in (0, {:.4g}] (k >= 1) satisfies both "
        "(best t = {:.4g} misses by {:.4g} in c). The statement's t >= 3 log_n(8/delta) only "
        "bounds t by the first "
        "lower bound on c. Violated at the theorem's own parameters: {}.",
        t_max, best_t, -best_gap, fmt::join(violated, ", "));
  }
  return report;
}

}  // namespace pqrl::learners::svm
