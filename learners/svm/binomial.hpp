#pragma once
/// \file
/// Exact binomial sampling and binomial tails, for the shot noise of J.3: R shots
/// of the |0…0⟩⟨0…0| measurement succeed independently with probability equal to
/// the overlap q, so the success count is Binomial(R, q).
///
/// Our own samplers (never std:: distributions, which are not portable): the same
/// Rng gives the same draws everywhere.

#include <cstdint>
#include <optional>

#include "pqrl/core/random.hpp"

namespace pqrl::learners::svm {

/// Gamma(a, 1) draw for a ≥ 1 by Marsaglia–Tsang, with the acceptance test written
/// so that it keeps full precision for any a (up to 1e18 and beyond). Unchecked.
double sample_gamma(Rng& rng, double a);

/// Beta(a, b) draw for a, b ≥ 1 as G_a/(G_a + G_b). Unchecked.
double sample_beta(Rng& rng, double a, double b);

/// Exact Binomial(trials, q) draw: beta splitting on order statistics (the i-th
/// smallest of m uniforms is Beta(i, m+1-i)) until at most 64 trials remain, then
/// one Bernoulli per trial; O(log trials) draws. Exact up to floating-point
/// rounding of the order statistics. Throws std::invalid_argument for q ∉ [0, 1].
std::uint64_t sample_binomial(Rng& rng, std::uint64_t trials, double q);

/// log Pr[Binomial(trials, q) = j] by Loader's saddle-point form (accurate to a
/// few ulps for any trials, unlike lgamma differences). Unchecked: q ∈ (0, 1), j ≤ trials.
long double binomial_log_pmf(std::uint64_t j, std::uint64_t trials, long double q);

/// Pr[Binomial(trials, q) ≥ m], summed term by term from the saddle-point pmf out
/// into the smaller tail (or 0/1 where that tail is below 1e-330). Returns nullopt
/// when the sum would need more than `max_terms` terms (m within a few standard
/// deviations of a mean with a huge variance): callers then draw the count itself.
std::optional<double> binomial_upper_tail(std::uint64_t trials, double q, std::uint64_t m,
                                          std::uint64_t max_terms = 100'000);

}  // namespace pqrl::learners::svm
