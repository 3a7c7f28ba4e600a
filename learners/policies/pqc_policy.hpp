#pragma once
/// \file
/// SOFTMAX-PQC and RAW-PQC policies (Jerbi et al. 2021, Def. 1 and Appendix A)
/// implementing learners::Policy on the simulator of learners/quantum.
///
/// Evaluation of π(·|s) for parameters p (flat layout of pqc_model.hpp):
///   |ψ> = U(p, s)|0…0> with the ansatz circuit of the model;
///   SOFTMAX: <O_a> = Σ_t coefficient_t · w[weight_t] · <ψ|Z_{qubits_t}|ψ>,
///            π(a|s) = exp(β<O_a>) / Σ_a' exp(β<O_a'>) (computed with log-sum-exp);
///   RAW:     π(a|s) = <ψ|P_a|ψ> = Σ_{i ∈ projectors[a]} |<i|ψ>|² (big-endian i).
/// Gradients: SOFTMAX ∇log π(a|s) = β(∇<O_a> - Σ_a' π(a'|s)∇<O_a'>), i.e. the
/// gradient of the single diagonal observable β(O_a - Σ_a' π(a'|s) O_a') with π
/// held fixed: one adjoint pass for every circuit parameter, and
/// ∂/∂w_j = β Σ_{t: weight_t = j} (δ_{a,a_t} - π(a_t|s)) coefficient_t <Z_t>.
/// RAW ∇log π(a|s) = ∇<P_a> / <P_a>: one adjoint pass of P_a / <P_a>.
/// A forward pass is cached: grad_log_prob(s, …) right after probabilities(s, …)
/// with the same s and parameters reuses the state. No allocation per call.

#include <Eigen/Core>

#include <memory>
#include <numbers>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/policy.hpp"
#include "pqrl/quantum/adjoint.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/shots.hpp"
#include "pqrl/quantum/simulator.hpp"

namespace pqrl::learners::policies {

/// Initialisation: φ ~ U[phi_low, phi_high), θ ~ U[theta_low, theta_high) (drawn
/// in flat order, all φ first, then all θ, from the given Rng), λ = lambda, w = w.
struct PqcInit {
  double phi_low = 0.0, phi_high = std::numbers::pi;
  double theta_low = 0.0, theta_high = std::numbers::pi;
  double lambda = 1.0;
  double w = 1.0;
};

/// Initial flat parameters of `model` drawn as PqcInit describes.
Eigen::VectorXd initial_parameters(const PqcModel& model, Rng& init_rng, const PqcInit& init = {});

/// Shot-based estimates (Lemmas 2 and 3): expectations and probabilities from R
/// measurements of the circuit, ∇log π from R measurements of each parameter-shifted circuit.
struct ShotEstimate {
  Eigen::VectorXd expectations;   ///< <O_a>~ (SOFTMAX) or <P_a>~ (RAW)
  Eigen::VectorXd probabilities;  ///< softmax_β(<O>~) or <P_a>~
  Eigen::VectorXd grad_log_prob;  ///< flat layout
  double log_prob = 0.0;
};

/// Common part of both PQC policies: model, layout, circuit workspace, parameters.
class PqcPolicy : public learners::Policy {
 public:
  /// The model (validated).
  const PqcModel& model() const noexcept { return model_; }
  /// The flat parameter layout.
  const PqcLayout& layout() const noexcept { return layout_; }
  /// The ansatz circuit.
  const quantum::Circuit& circuit() const noexcept { return simulator_.circuit(); }

  int num_actions() const override { return model_.num_actions(); }
  Eigen::Index input_dim() const override { return model_.qubits; }
  Eigen::Index num_parameters() const override { return layout_.total; }
  std::vector<ParameterGroup> parameter_groups() const override {
    return policies::parameter_groups(layout_);
  }
  const Eigen::VectorXd& parameters() const override { return parameters_; }
  void set_parameters(const Eigen::VectorXd& parameters) override;

  /// Writes <O_a> (SOFTMAX) or <P_a> (RAW) for every action into `out`; throws
  /// std::invalid_argument for an input of the wrong length or with non-finite entries.
  virtual void expectations(const Eigen::VectorXd& s, Eigen::VectorXd& out) = 0;

  /// Estimates from `shots` measurements per circuit, seeded by `rng`. Throws as
  /// grad_log_prob(), std::invalid_argument for shots < 1, and std::domain_error
  /// when the estimated π(a|s) is 0 (RAW).
  virtual ShotEstimate estimate_with_shots(const Eigen::VectorXd& s, int action, int shots,
                                           Rng& rng) = 0;

  /// The state U(p, s)|0…0> (runs the circuit unless cached).
  const quantum::StateVector& state(const Eigen::VectorXd& s);

 protected:
  PqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters, const char* class_name);
  /// Binds s and runs the circuit unless the state for (s, parameters) is cached.
  void forward(const Eigen::VectorXd& s, const char* where);
  void check_action(int action, const char* where) const;
  std::span<double> circuit_part(Eigen::VectorXd& gradient) const noexcept {
    return {gradient.data(), static_cast<std::size_t>(layout_.circuit_size)};
  }

  PqcModel model_;
  PqcLayout layout_;
  const char* class_name_;
  Eigen::VectorXd parameters_;
  quantum::Simulator simulator_;
  quantum::AdjointDifferentiator adjoint_;
  std::vector<double> diagonal_;  // the observable of the current backward pass
  bool cached_ = false;
};

/// SOFTMAX-PQC: π(a|s) = softmax_β(<O_a>).
class SoftmaxPqcPolicy final : public PqcPolicy {
 public:
  /// Policy of a SOFTMAX model with the given flat parameters; throws
  /// std::invalid_argument for another kind, an invalid model or a length mismatch.
  SoftmaxPqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters);

  void probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) override;
  double grad_log_prob(const Eigen::VectorXd& s, int action, Eigen::VectorXd& gradient) override;
  bool has_beta() const override { return true; }
  double beta() const override { return model_.beta; }
  /// Sets β; throws std::invalid_argument unless finite and > 0.
  void set_beta(double beta) override;
  std::unique_ptr<Policy> clone() const override;
  void expectations(const Eigen::VectorXd& s, Eigen::VectorXd& out) override;
  ShotEstimate estimate_with_shots(const Eigen::VectorXd& s, int action, int shots,
                                   Rng& rng) override;

 private:
  struct Term {
    int action, mask, weight;
    double coefficient;
  };
  void compute_expectations();  // from the current state into z_values_ and o_values_
  void softmax_from_o(Eigen::VectorXd& probabilities) const;
  std::vector<quantum::DiagonalObservable> z_strings_;  // one per distinct Z string
  std::vector<Term> terms_;
  Eigen::VectorXd z_values_, o_values_, probabilities_, alpha_;
};

/// RAW-PQC: π(a|s) = <P_a>.
class RawPqcPolicy final : public PqcPolicy {
 public:
  /// Policy of a RAW model with the given flat parameters; throws
  /// std::invalid_argument for another kind, an invalid model or a length mismatch.
  RawPqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters);

  void probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) override;
  /// Throws std::domain_error when <P_a> = 0 for the chosen action.
  double grad_log_prob(const Eigen::VectorXd& s, int action, Eigen::VectorXd& gradient) override;
  std::unique_ptr<Policy> clone() const override;
  void expectations(const Eigen::VectorXd& s, Eigen::VectorXd& out) override;
  ShotEstimate estimate_with_shots(const Eigen::VectorXd& s, int action, int shots,
                                   Rng& rng) override;

 private:
  std::vector<int> label_;  // action of each basis state
  std::vector<quantum::DiagonalObservable> projectors_;
  Eigen::VectorXd values_;
};

/// A SOFTMAX-PQC or RAW-PQC policy of `model` (validated) with parameters drawn from
/// `init_rng` as `init` describes. Throws std::invalid_argument for an invalid model.
std::unique_ptr<learners::Policy> make_pqc_policy(const PqcModel& model, Rng& init_rng,
                                                  const PqcInit& init = {});

/// As make_pqc_policy(), with given flat parameters, returning the concrete type.
std::unique_ptr<PqcPolicy> make_pqc_policy(const PqcModel& model,
                                           const Eigen::VectorXd& parameters);

}  // namespace pqrl::learners::policies
