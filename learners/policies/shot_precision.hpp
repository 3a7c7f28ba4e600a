#pragma once
/// \file
/// How many shots a SOFTMAX-PQC policy needs (Lemmas 2 and 3 of Jerbi et al. 2021,
/// Appendix B). Lemma 2: expectations within ε of the truth give a policy with
/// TV(π~, π) = Σ_a |π~(a|s) − π(a|s)| ≤ 2 sinh(2βε) (the paper's TV, without the ½).
/// Lemma 3: derivatives ∂_i<O_a> within ε and expectations within
/// ε′ = ε / (4β max_a ‖O_a‖) give ‖∇log π~(a|s) − ∇log π(a|s)‖_∞ ≤ 3βε + O(βε³).
/// Hoeffding's inequality turns a precision into shots R for a failure probability δ.

#include <Eigen/Core>

#include "pqrl/learners/policies/pqc_policy.hpp"

namespace pqrl::learners::policies {

/// Lemma 3's split of a target ε: the precision of the derivatives and of the expectations.
struct PrecisionSplit {
  /// ε: additive error allowed on every ∂_i<O_a>.
  double derivative = 0.0;
  /// ε′ = ε / (4β max_a ‖O_a‖): additive error allowed on every <O_a>.
  double expectation = 0.0;
};

/// ε′ = ε (4β max_a ‖O_a‖)^(-1), Lemma 3 (Appendix B.2, the precision of its statement,
/// chosen so that the 4βε′ Σ_a x_{a,i} term of Eq. (8) is at most ε). Throws
/// std::invalid_argument unless ε, β and the norm are finite and > 0.
PrecisionSplit lemma3_precision(double epsilon, double beta, double max_observable_norm);

/// Lemma 2's bound 2 sinh(2βε) on Σ_a |π~ − π| (Appendix B.1, after Eq. (7)) for
/// expectations within ε.
double lemma2_total_variation_bound(double beta, double expectation_error);

/// The expectation precision ε at which Lemma 2's bound equals `total_variation`:
/// asinh(tv / 2) / (2β). Throws std::invalid_argument unless tv and β are finite and > 0.
double lemma2_expectation_precision(double total_variation, double beta);

/// A rigorous form of Lemma 3's bound (no O(·) terms): with |∂_i<O_a>~ − ∂_i<O_a>| ≤ ε,
/// |<O_a>~ − <O_a>| ≤ ε′ and |∂_i<O_a>| ≤ D for all a, i,
///   |∂_i log π~(a) − ∂_i log π(a)| ≤ β(2ε + 2 sinh(2βε′)(D + ε)),
/// from |Σ_a π~∂~ − Σ_a π∂| ≤ Σ_a |π~ − π|·|∂~| + Σ_a π|∂~ − ∂| ≤ 2 sinh(2βε′)(D + ε) + ε
/// (Lemma 2 for the first sum). At ε′ = ε/(4βD) it is 3βε + O(βε²/D), the lemma's 3βε.
double lemma3_gradient_bound(double beta, double derivative_error, double expectation_error,
                             double derivative_bound);

/// Hoeffding with a union bound: the least R such that each of `estimates` means of R
/// independent values in [−bound, bound] is within `precision` of its expectation, all
/// at once with probability ≥ 1 − δ: R = ⌈2 bound² ln(2·estimates/δ) / precision²⌉
/// (P(|mean − E| ≥ t) ≤ 2 exp(−R t² / (2 bound²)) for a range of width 2·bound). Throws
/// std::invalid_argument for precision, bound ≤ 0, δ outside (0, 1), estimates < 1, and
/// std::overflow_error when R would exceed 2^62.
long long hoeffding_shots(double precision, double bound, double delta, long long estimates);

/// What propose_shots() returns: R and the quantities it came from.
struct ShotProposal {
  /// The proposed shots per circuit: max(shots_expectations, shots_derivatives).
  long long shots = 0;
  /// R for the expectations <O_a> to ε′ and for the derivatives ∂_i<O_a> to ε.
  long long shots_expectations = 0, shots_derivatives = 0;
  /// ε′ and ε (Lemma 3's split).
  PrecisionSplit precision;
  /// max_a ‖O_a‖ (largest |eigenvalue| of the diagonal O_a, weights included).
  double max_observable_norm = 0.0;
  /// D: a bound on every |∂_i<O_a>| and on the range of its per-shot estimate.
  double derivative_bound = 0.0;
  /// Estimates covered by the union bound: A expectations and A·P derivatives.
  long long estimates = 0;
  /// Lemma 2 at ε′: 2 sinh(2βε′), the TV bound π~ keeps with probability ≥ 1 − δ.
  double total_variation_bound = 0.0;
  /// lemma3_gradient_bound(β, ε, ε′, D): the ℓ∞ bound ∇log π~ keeps with probability ≥ 1 − δ.
  double gradient_bound = 0.0;
};

/// Shots per circuit for `policy` at input s so that, with probability ≥ 1 − δ, all its
/// estimates (parameter-shift derivatives, each shifted circuit measured R times, and
/// the expectations of the unshifted circuit) reach Lemma 3's precisions for ε:
///  - <O_a>~: mean of R values o_a(i) ∈ [−‖O_a‖, ‖O_a‖], precision ε′;
///  - ∂<O_a>~ for a circuit parameter: mean of R values c·(o⁺ − o⁻)/2 with c = 1 or the
///    encoded input s_j (encoding angles λ·s_j), so in [−|c|‖O_a‖, |c|‖O_a‖]; for a
///    weight w_j: mean of Σ coefficient·z over its terms; D is the largest such range;
///  - δ is shared by the A + A·P estimates (union bound).
/// Throws std::invalid_argument for a RAW-PQC policy, ε ≤ 0 or δ outside (0, 1), and
/// as probabilities() for a bad s.
ShotProposal propose_shots(SoftmaxPqcPolicy& policy, const Eigen::VectorXd& s, double epsilon,
                           double delta);

/// Shots per circuit so that Σ_a|π~ − π| ≤ `total_variation` with probability ≥ 1 − δ
/// (Lemma 2 at lemma2_expectation_precision(tv, β), Hoeffding over the A expectations).
long long shots_for_total_variation(SoftmaxPqcPolicy& policy, double total_variation, double delta);

}  // namespace pqrl::learners::policies
