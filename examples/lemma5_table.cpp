// Lemma 5 across its parameter ranges: the exact value V(s0) of Cliffwalk-DLP (Eq. 11,
// solved exactly) for policies at the two accuracies the proof uses, next to Appendix H's
// bounds, on a grid of slip probabilities δ and discounts γ. Prints a Markdown table.
//
//   build/examples/lemma5_table [--states N] [--seed S]
//
// A policy enters only through π(i) = Pr[correct action in state i], so no discrete log is
// needed: "x on a random subset" is correct with certainty on a seeded random fraction x of
// the N states and wrong elsewhere; "x in one block" is correct on one contiguous run of
// the cliff (the arrangement the walk's structure favours most); "x everywhere" has
// π(i) = x in every state. The lemma's claims, checked in every row: for Acc ≤ 0.51,
// V(s0) ≤ Eq. 12 and Eq. 12 − V_rand = g ≤ 0.1 inside δ ≥ 0.86, γ ≤ 0.9; for Acc = 0.99,
// V(s0) ≥ Eq. 13 ≥ −0.1 for γ ≤ 0.9.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/cliffwalk_value.hpp"

namespace {

namespace envs = pqrl::envs;

std::vector<double> random_subset(int states, double fraction, pqrl::Rng& rng) {
  std::vector<int> order(static_cast<std::size_t>(states));
  std::iota(order.begin(), order.end(), 0);
  for (int i = states - 1; i > 0; --i) {
    const auto j = static_cast<int>(pqrl::uniform_below(rng, static_cast<std::uint64_t>(i + 1)));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }
  std::vector<double> pi(static_cast<std::size_t>(states), 0.0);
  const auto correct = static_cast<int>(fraction * states + 0.5);
  for (int k = 0; k < correct; ++k)
    pi[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 1.0;
  return pi;
}

std::vector<double> one_block(int states, double fraction) {
  std::vector<double> pi(static_cast<std::size_t>(states), 0.0);
  const auto correct = static_cast<int>(fraction * states + 0.5);
  std::fill(pi.begin(), pi.begin() + correct, 1.0);
  return pi;
}

double value(const std::vector<double>& pi, double gamma, double delta) {
  return envs::cliffwalk_exact_values(pi, gamma, delta).initial_value;
}

}  // namespace

int main(int argc, char** argv) {
  int states = 4000;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--states") {
      states = std::atoi(argv[i + 1]);
    } else if (flag == "--seed") {
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else {
      std::cerr << "lemma5_table: unknown option '" << flag << "' (expected --states, --seed)\n";
      return 2;
    }
  }
  if (states < 10 || states > 10'000'000) {
    std::cerr << "lemma5_table: --states " << states << " outside [10, 10000000]\n";
    return 2;
  }
  pqrl::Rng rng(seed);
  const auto low_subset = random_subset(states, 0.51, rng);
  const auto high_subset = random_subset(states, 0.99, rng);
  const auto low_block = one_block(states, 0.51);
  const auto high_block = one_block(states, 0.99);
  const std::vector<double> low_all(static_cast<std::size_t>(states), 0.51);
  const std::vector<double> high_all(static_cast<std::size_t>(states), 0.99);

  std::cout << fmt::format(
      "Cliffwalk-DLP, {} states (seed {}). Acc = 0.51: exact V(s0) (random subset / one block "
      "/ everywhere), Eq. 12 bound, V_rand, g = Eq. 12 − V_rand. Acc = 0.99: exact V(s0) "
      "(random subset / one block / everywhere), Eq. 13 bound.\n\n",
      states, seed);
  std::cout << "| δ | γ | V(s0), Acc 0.51 | Eq. 12 | V_rand | g | V(s0), Acc 0.99 | Eq. 13 | "
               "claims |\n|---|---|---|---|---|---|---|---|---|\n";
  bool all_hold = true;
  for (const double delta : {0.86, 0.9, 0.95, 1.0}) {
    for (const double gamma : {0.0, 0.5, 0.8, 0.9}) {
      const double lo[3] = {value(low_subset, gamma, delta), value(low_block, gamma, delta),
                            value(low_all, gamma, delta)};
      const double hi[3] = {value(high_subset, gamma, delta), value(high_block, gamma, delta),
                            value(high_all, gamma, delta)};
      const double upper = envs::cliffwalk_upper_bound(0.51, gamma, delta);
      const double random_value = envs::cliffwalk_random_value(gamma);
      const double gap = envs::cliffwalk_hardness_gap(0.51, delta, gamma);
      const double lower = envs::cliffwalk_lower_bound(0.99, gamma);
      constexpr double slack = 1e-12;  // rounding of the exact solve
      bool hold = gap <= 0.1 && lower >= -0.1 - slack;
      for (double v : lo) hold = hold && v <= upper + slack;
      for (double v : hi) hold = hold && v >= lower - slack;
      all_hold = all_hold && hold;
      std::cout << fmt::format(
          "| {} | {} | {:.4f} / {:.4f} / {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} / {:.4f} / "
          "{:.4f} | {:.4f} | {} |\n",
          delta, gamma, lo[0], lo[1], lo[2], upper, random_value, gap, hi[0], hi[1], hi[2], lower,
          hold ? "hold" : "FAIL");
    }
  }
  std::cout << (all_hold ? "\nEvery claim holds on the grid.\n"
                         : "\nSome claim FAILS on the grid (see the rows marked FAIL).\n");
  return all_hold ? 0 : 1;
}
