#pragma once
/// \file
/// Parameter-shift gradients, the second method beside the adjoint pass: for a
/// rotation exp(-iθP/2) with P² = I, ∂<M>/∂θ = (<M>(θ + π/2) - <M>(θ - π/2)) / 2
/// exactly. Two circuit runs per trainable op; the same chain rule as the adjoint
/// pass maps op angles to parameters. With finite shots every shifted circuit is
/// measured R times (the setting of Lemma 3).

#include <Eigen/Core>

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

/// Shot-based parameter-shift Jacobian J(a, k) ≈ ∂<M_a>/∂p_k and values v_a ≈ <M_a>:
/// the unshifted circuit and each of the 2·(trainable ops) shifted circuits are
/// sampled `shots` times with `rng`; all observables are estimated from the same
/// outcomes. Resizes `jacobian` and `values`; leaves simulator.state() as after run().
/// Throws std::invalid_argument for shots < 1 or mismatched observables.
void shot_parameter_shift_jacobian(Simulator& simulator, ShotSampler& sampler,
                                   std::span<const DiagonalObservable> observables, int shots,
                                   Rng& rng, Eigen::MatrixXd& jacobian, Eigen::VectorXd& values);

}  // namespace pqrl::quantum
