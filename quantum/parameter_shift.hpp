#pragma once
/// \file
/// Parameter-shift gradients, the second method beside the adjoint pass: for a
/// rotation exp(-iθP/2) with P² = I, ∂<M>/∂θ = (<M>(θ + π/2) - <M>(θ - π/2)) / 2
/// exactly. Two circuit runs per trainable op; the same chain rule as the adjoint
/// pass maps op angles to parameters. With finite shots every shifted circuit is
/// measured R times (the setting of Lemma 3).

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <span>

#include "pqrl/core/random.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/shots.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace pqrl::quantum {

/// Exact parameter-shift gradient of <M>, M = diag(diagonal), into `gradient`
/// (length circuit().num_parameters()); returns <M> at the bound angles. Leaves
/// simulator.state() as after run(). Throws std::invalid_argument on size mismatches.
double parameter_shift_gradient(Simulator& simulator, std::span<const double> diagonal,
                                std::span<double> gradient);

/// Number of trainable ops of `circuit` (parameter angles and encoding angles p_k·s_j):
/// a parameter-shift gradient runs 2 shifted circuits for each.
int num_trainable_ops(const Circuit& circuit) noexcept;

/// Estimates <M_a> of every observable on the circuit with op `op`'s angle shifted by
/// `shift` radians, writing them into `values` (one per observable). The
/// source may be exact, shot-based or noisy; parameter_shift_jacobian only combines.
using ShiftedEstimate = std::function<void(std::size_t op, double shift, Eigen::VectorXd& values)>;

/// The parameter-shift Jacobian J(a, k) ≈ ∂<M_a>/∂p_k from `estimate` (called twice per
/// trainable op, in op order, +π/2 before −π/2), for `num_observables` observables of the
/// circuit of `simulator` (whose bound input gives the chain factors of encoding angles).
/// Resizes `jacobian` to num_observables × circuit().num_parameters().
///
/// Chain rule: an op reading parameter p_k directly has angle θ = p_k, ∂θ/∂p_k = 1; an
/// encoding op has θ = λ_k·s_j, so ∂<M>/∂λ_k = s_j·∂<M>/∂θ, and the shift rule applies to
/// θ (the product angle: exp(-iθP/2) with P² = I is exact under θ → θ ± π/2 whatever
/// produced θ), giving ∂<M>/∂λ_k = s_j·(<M>(θ + π/2) − <M>(θ − π/2))/2. Parameters read by
/// several ops sum their ops' terms.
void parameter_shift_jacobian(const Simulator& simulator, Eigen::Index num_observables,
                              const ShiftedEstimate& estimate, Eigen::MatrixXd& jacobian);

/// Shot-based parameter-shift Jacobian J(a, k) ≈ ∂<M_a>/∂p_k and values v_a ≈ <M_a>:
/// the unshifted circuit and each of the 2·(trainable ops) shifted circuits are
/// sampled `shots` times with `rng`; all observables are estimated from the same
/// outcomes. Resizes `jacobian` and `values`; leaves simulator.state() as after run().
/// Throws std::invalid_argument for shots < 1 or mismatched observables.
void shot_parameter_shift_jacobian(Simulator& simulator, ShotSampler& sampler,
                                   std::span<const DiagonalObservable> observables, int shots,
                                   Rng& rng, Eigen::MatrixXd& jacobian, Eigen::VectorXd& values);

}  // namespace pqrl::quantum
