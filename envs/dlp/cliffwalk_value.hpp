#pragma once
/// \file
/// The value function of Cliffwalk-DLP and the bounds of Appendix H, as functions.
///
/// A policy enters through π(i) = Pr[correct action in state i], i = 1…p−1. Its
/// values solve the linear system of Eq. (11):
///   V(i) = π(i)·γ·((1−δ)V(i+1) + δ·mean_j V(j)) − (1 − π(i)),  V(p) ≡ V(1),
/// and V(s0) = mean_i V(i) (episodes start uniformly). Bounds with Acc = mean_i π(i):
///   Eq. (12)  V(s0) ≤ (Acc − 1)/(1 − Acc·γ·δ),
///   Eq. (13)  V(s0) ≥ (Acc − 1)/(1 − γ),
///   V_rand = −1/(2 − γ),  V_opt = 0,
///   Eq. (14)  g(x, δ, γ) = (x − 1)/(1 − δγx) + 1/(2 − γ)   (g(0.51, 0.86, 0.9) ≈ 0.0995).

#include <span>
#include <vector>

#include "pqrl/dlp/concept.hpp"

namespace pqrl::envs {

/// V_rand(s0) = −1/(2 − γ); γ ∈ [0, 1] else std::invalid_argument.
double cliffwalk_random_value(double gamma);

/// Eq. (12): (Acc − 1)/(1 − Acc·γ·δ). Throws std::invalid_argument for arguments
/// outside [0, 1] and std::domain_error when Acc·γ·δ = 1.
double cliffwalk_upper_bound(double accuracy, double gamma, double delta);

/// Eq. (13): (Acc − 1)/(1 − γ). Throws std::invalid_argument for arguments outside
/// [0, 1] or γ = 1.
double cliffwalk_lower_bound(double accuracy, double gamma);

/// Eq. (14): g(x, δ, γ) = (x − 1)/(1 − δγx) + 1/(2 − γ), the upper bound's margin
/// over V_rand. Throws std::invalid_argument for arguments outside [0, 1] and
/// std::domain_error at (1, 1, 1).
double cliffwalk_hardness_gap(double x, double delta, double gamma);

/// The exact solution of Eq. (11).
struct CliffwalkValues {
  /// V(i) for i = 1…p−1 (index i−1).
  std::vector<double> values;
  /// V(s0) = mean_i V(i).
  double initial_value = 0.0;
  /// Acc = mean_i π(i).
  double accuracy = 0.0;
};

/// Solves Eq. (11) in O(p) by unrolling the cycle (V is affine in the mean).
/// `correct_probability[i−1]` = π(i) ∈ [0, 1]; γ ∈ [0, 1), δ ∈ [0, 1]. Throws
/// std::invalid_argument for an empty span, a value outside [0, 1] or γ = 1.
CliffwalkValues cliffwalk_exact_values(std::span<const double> correct_probability, double gamma,
                                       double delta);

/// The same by a dense LU solve of (I − γ·diag(π)·((1−δ)S + δ/N·11ᵀ))V = π − 1
/// (a second method for the tests); at most 4096 states, else std::invalid_argument.
CliffwalkValues cliffwalk_exact_values_dense(std::span<const double> correct_probability,
                                             double gamma, double delta);

/// f_s(x) for every x = 1…p−1 (index x−1), by walking y = 0…p−2 through g^y:
/// O(p) time and memory, for evaluation at small p only (p < 2^26, else
/// std::invalid_argument). Never given to agents.
std::vector<int> all_labels(const dlp::Concept& target);

}  // namespace pqrl::envs
