#pragma once
/// \file
/// How many classifiers the majority vote needs (Appendix I.2, and the boosting of
/// Lemmas 4–5): each of M classifiers, trained on its own segment of the training
/// states, reaches accuracy ≥ 1 − ε independently with probability ≥ p (Theorem 2 of
/// Liu et al. at failure probability δ: p = 1 − δ); the vote is a success when more
/// than half of them are, so it fails with probability at most the binomial tail
///     P_fail(M, p) = P[Binomial(M, p) ≤ (M − 1)/2].
/// The proof's M = O(log 1/δ′) is the smallest odd M with P_fail(M, p) ≤ δ′. Hoeffding
/// bounds the tail by exp(−2M(p − 1/2)²), giving the closed form
///     M ≤ ⌈ln(1/δ′) / (2(p − 1/2)²)⌉ (made odd),
/// the constant behind the O(·): 18·ln(1/δ′) at the lemma's p = 2/3. Lemma 6 (I.2)
/// asks for 1 − δ′ = 0.98/0.99, i.e. δ′ = 1/99.

namespace pqrl::learners::agents {

/// δ′ of Appendix I.2: (1 − δ′)·0.99 = 0.98.
inline constexpr double lemma6_boost_delta = 1.0 - 0.98 / 0.99;

/// P[Binomial(votes, p) ≤ (votes − 1)/2], exact (summed in log space). Throws
/// std::invalid_argument for an even or non-positive vote count or p ∉ [0, 1].
double majority_failure_probability(int votes, double p);

/// The smallest odd M with majority_failure_probability(M, p) ≤ δ′ (M ≤ 100,001).
/// Throws std::invalid_argument for p ∉ (1/2, 1] or δ′ ∉ (0, 1), or when no M up to
/// the cap suffices.
int boosting_votes(double p, double delta_prime);

/// Hoeffding's closed form: the smallest odd M ≥ ln(1/δ′)/(2(p − 1/2)²) (≥ 1); always
/// ≥ boosting_votes(p, δ′). Same domain as boosting_votes.
int hoeffding_votes(double p, double delta_prime);

}  // namespace pqrl::learners::agents
