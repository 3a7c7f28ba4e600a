#pragma once
/// \file
/// The concept class {f_s} of Liu et al. (Jerbi et al. 2021, Appendix F) and the
/// sampler of labelled points that lets DLP environments scale to 2048-bit p
/// without ever solving a discrete log.
///
/// Convention: for a generator g of Z_p^* and s ∈ [0, p−2],
///   f_s(x) = +1  iff  log_g(x) ∈ {s, s+1, ..., s + (p−3)/2}  (mod p−1),  else −1.
/// The interval wraps around modulo p − 1 and holds (p−1)/2 logs, so exactly
/// (p−1)/2 elements get +1 and the labels sum to 0 over Z_p^*.
///
/// Who may see what: a LabelledPoint (x and its label) is what a classical agent
/// may see. The log y of a sampled point is a SampledLog, a separate, explicitly
/// named type, so that passing it on is always a visible decision.

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"

namespace pqrl::dlp {

/// The labelling function f_s over Z_p^* with generator g.
class Concept {
 public:
  /// Throws std::domain_error when p < 3, g ∉ [1, p−1] or g does not generate Z_p^*,
  /// and std::out_of_range when s ∉ [0, p−2]; messages name the value.
  Concept(Group group, BigInt g, BigInt s);

  /// The group Z_p^*.
  const Group& group() const { return group_; }
  /// The generator g whose logs define the concept.
  const BigInt& g() const { return g_; }
  /// The concept index s ∈ [0, p−2]: +1 starts at log s.
  const BigInt& s() const { return s_; }

  /// f_s of the element whose log is y (any integer, taken mod p−1): +1 or −1.
  /// Cheap for any p: no log is solved.
  int label_of_log(const BigInt& y) const;
  /// f_s(x) for x ∈ [1, p−1] (std::domain_error otherwise). Solves log_g(x) with
  /// dlog(), so it is only practical for small p (see dlog.hpp).
  int label(const BigInt& x) const;

 private:
  Group group_;
  BigInt g_;
  BigInt s_;
  BigInt half_minus_one_;  // (p−3)/2, the last offset of the +1 interval
};

/// A point as a classical agent may see it: x ∈ Z_p^* and f_s(x) ∈ {+1, −1}.
struct LabelledPoint {
  /// The element of Z_p^*.
  BigInt x;
  /// f_s(x): +1 or −1.
  int label = 0;
  friend bool operator==(const LabelledPoint&, const LabelledPoint&) = default;
};

/// The secret log of a sampled point, kept apart from LabelledPoint on purpose.
struct SampledLog {
  /// log_g(x) ∈ [0, p−2].
  BigInt y;
  friend bool operator==(const SampledLog&, const SampledLog&) = default;
};

/// A sampled point with its log: `point` may go to agents, `log` only to the
/// quantum simulation oracle.
struct LabelledSample {
  /// What an agent may see.
  LabelledPoint point;
  /// What only the quantum simulation oracle may see.
  SampledLog log;
};

/// Draws y uniformly in Z_{p−1} from `rng` and returns x = g^y with f_s(x) and y.
/// Costs one modular exponentiation: works for p of any size.
LabelledSample sample_labelled_point(const Concept& target, Rng& rng);

}  // namespace pqrl::dlp
