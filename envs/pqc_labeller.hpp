#pragma once
/// \file
/// The environment-generating PQC of SL-PQC and Cliffwalk-PQC (Sec. 4.2 of the paper;
/// our reading): a RAW-PQC on 2 qubits of depth 4 with parity projectors, evaluated by
/// a small 4-amplitude simulator of its own (envs/ must not depend on learners/).
///
/// The circuit, for input s = (s0, s1), qubit 0 the most significant bit of the
/// amplitude index (Cirq's order, so index 2 is |10⟩), R_P(θ) = exp(−iθP/2):
///   H on both qubits;
///   for l = 0 … 3: on each qubit q: Ry(φ[(l·2+q)·2]) then Rz(φ[(l·2+q)·2+1]);
///                  CZ(0, 1);
///                  on each qubit q: Ry(λ[(l·2+q)·2]·s_q) then Rz(λ[(l·2+q)·2+1]·s_q);
///   a final layer l = 4: on each qubit q: Ry(φ[(8+q)·2]) then Rz(φ[(8+q)·2+1]).
/// That is the parameter layout of learners' PQC policies (20 φ, 16 λ, no θ).
/// π_env(0|s) = ⟨P_even⟩ with P_even = |00⟩⟨00| + |11⟩⟨11|, π_env(1|s) = ⟨P_odd⟩.
/// The labelling function is f(s) = argmax_a π_env(a|s) (action 0 on a tie).

#include <Eigen/Core>

#include <array>
#include <complex>
#include <cstdint>
#include <string_view>

#include "pqrl/core/random.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace pqrl::envs {

/// A 2-qubit, depth-4 RAW-PQC with parity projectors, as a labelling function on [0, 2π]².
class PqcLabeller {
 public:
  static constexpr int num_qubits = 2;
  static constexpr int depth = 4;
  /// (depth + 1) · num_qubits · 2 rotation angles.
  static constexpr int num_phi = (depth + 1) * num_qubits * 2;
  /// depth · num_qubits · 2 scaling parameters.
  static constexpr int num_lambda = depth * num_qubits * 2;

  /// From explicit parameters in the layout of the file comment. Throws
  /// std::invalid_argument for sizes other than 20 and 16 or non-finite entries.
  PqcLabeller(const Eigen::VectorXd& phi, const Eigen::VectorXd& lambda);

  /// The generating PQC of environment seed `seed`: a randomly initialised RAW-PQC
  /// drawn as the PQC policies initialise theirs: with Rng rng(seed), φ[k] =
  /// uniform(rng, 0, π) for k = 0 … 19 in layout order, and every λ = 1.
  static PqcLabeller from_seed(std::uint64_t seed);

  /// The final state's 4 amplitudes (index b0·2 + b1).
  std::array<std::complex<double>, 4> amplitudes(double s0, double s1) const;
  /// (π_env(0|s), π_env(1|s)) = (⟨P_even⟩, ⟨P_odd⟩).
  std::array<double, 2> probabilities(double s0, double s1) const;
  /// f(s) = argmax_a π_env(a|s): 0 when π_env(0|s) ≥ π_env(1|s), else 1.
  int label(double s0, double s1) const;
  /// |π_env(0|s) − 1/2|, the margin of s.
  double margin_of(double s0, double s1) const;

  const Eigen::VectorXd& phi() const { return phi_; }
  const Eigen::VectorXd& lambda() const { return lambda_; }

 private:
  Eigen::VectorXd phi_;
  Eigen::VectorXd lambda_;
  // Bound to [φ, λ] once; each evaluation rebinds the input only. Mutable because
  // evaluation is logically const; a labeller (like the environment holding it) is
  // therefore not to be shared between threads: copies are independent.
  mutable quantum::Simulator simulator_;
};

/// The side of the square [0, 2π)² states are drawn from.
double pqc_state_range();

/// Throws std::invalid_argument (message starting with `where`) unless margin ∈ [0, 0.5)
/// and some state of a 64×64 grid over [0, 2π)² has a margin of at least `margin`
/// under `labeller` (so rejection sampling can succeed).
void check_margin(std::string_view where, const PqcLabeller& labeller, double margin);

/// A state and its label f(s).
struct LabelledPqcState {
  Eigen::Vector2d s;
  int label = 0;
};

/// A state drawn uniformly from [0, 2π)² (s0 first, then s1), redrawn until its
/// margin is at least `margin`, with its label (from the same circuit evaluation).
/// Throws std::runtime_error after 10^6 rejections.
LabelledPqcState draw_labelled_pqc_state(const PqcLabeller& labeller, double margin, Rng& rng);

/// draw_labelled_pqc_state(...).s.
Eigen::Vector2d draw_pqc_state(const PqcLabeller& labeller, double margin, Rng& rng);

}  // namespace pqrl::envs
