#pragma once
/// \file
/// SOFTMAX-PQC and RAW-PQC policies (Jerbi et al. 2021, Def. 1 and Appendix A)
/// implementing learners::Policy on the simulator of learners/quantum.
///
/// Evaluation of π(·|s) for parameters p (flat layout of pqc_model.hpp):
///   |ψ> = U(p, s)|0…0> with the ansatz circuit of the model;
///   SOFTMAX: <O_a> = Σ_t coefficient_t · w[weight_t] · <ψ|P_t|ψ> (P_t a Z string, or
///            any Pauli string of a "pauli" term, through quantum::PauliSum),
///            π(a|s) = exp(β<O_a>) / Σ_a' exp(β<O_a'>) (computed with log-sum-exp);
///   RAW:     π(a|s) = <ψ|P_a|ψ> = Σ_{i ∈ projectors[a]} |<i|ψ>|² (big-endian i).
/// Gradients: SOFTMAX ∇log π(a|s) = β(∇<O_a> - Σ_a' π(a'|s)∇<O_a'>), i.e. the
/// gradient of the single observable M = β(O_a - Σ_a' π(a'|s) O_a') with π held
/// fixed: one adjoint pass for every circuit parameter (λ = M|ψ>: the diagonal part
/// times ψ, plus the Pauli strings' P|ψ> when the model has X or Y letters), and
/// ∂/∂w_j = β Σ_{t: weight_t = j} (δ_{a,a_t} - π(a_t|s)) coefficient_t <P_t>.
/// RAW ∇log π(a|s) = ∇<P_a> / <P_a>: one adjoint pass of P_a / <P_a>.
/// A forward pass is cached: grad_log_prob(s, …) right after probabilities(s, …)
/// with the same s and parameters reuses the state. No allocation per call.

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/policy.hpp"
#include "pqrl/quantum/adjoint.hpp"
#include "pqrl/quantum/batch.hpp"
#include "pqrl/quantum/noise.hpp"
#include "pqrl/quantum/observable.hpp"
#include "pqrl/quantum/pauli_measurement.hpp"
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

/// How estimated_probabilities() and estimated_grad_log_prob() measure their circuits:
/// the policy as it would run on hardware (Lemmas 2–3), optionally under noise.
struct EstimationOptions {
  /// Measurements per circuit; 0: exact expectations (noiseless) or trajectory means
  /// (under noise).
  int shots = 0;
  /// Noise on every circuit; noiseless: the state-vector simulator. Under noise with
  /// shots, every shot is one trajectory (quantum/noise.hpp's sample()).
  quantum::NoiseModel noise;
  /// Under noise without shots: trajectories averaged per circuit (≥ 1).
  int trajectories = 1;
  friend bool operator==(const EstimationOptions&, const EstimationOptions&) = default;
};

/// Throws std::invalid_argument "WHAT: …" naming the value: shots < 0, trajectories < 1,
/// a noise probability outside [0, 1].
void check_estimation(const EstimationOptions& options, std::string_view what);

/// How a PQC policy runs its noiseless circuit (the trajectory simulator under noise is
/// unaffected).
enum class CircuitSimulation {
  /// Op by op, the default: the same bits on every machine and for every thread count;
  /// every result pqrl promises bit for bit (training runs, the separation table) uses it.
  op_by_op,
  /// quantum::fastest_options(qubits, 1): op by op below quantum::euler_min_qubits, the
  /// Euler pass from there (forward and adjoint). Equal to op_by_op to rounding (states
  /// to 1e-12, gradients to 1e-10 in the tests), not bit for bit.
  fused,
};

/// "op-by-op" or "fused".
std::string_view circuit_simulation_name(CircuitSimulation simulation) noexcept;
/// Inverse of circuit_simulation_name(); throws std::invalid_argument naming the value and
/// the two names.
CircuitSimulation parse_circuit_simulation(std::string_view name);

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

  /// Sets how the noiseless circuit is run (kept by clone()). Every later call uses it;
  /// the parameters stay bound.
  void set_simulation(CircuitSimulation simulation);
  /// The current circuit simulation (default: op by op).
  CircuitSimulation simulation() const noexcept { return simulation_; }

  /// Sets how the estimated_* methods measure (kept by clone()); throws as
  /// check_estimation().
  void set_estimation(const EstimationOptions& options);
  /// The current estimation options (default: exact, noiseless).
  const EstimationOptions& estimation() const noexcept { return estimation_; }
  /// π~(·|s) from the estimated expectations of the unshifted circuit (shots and noise as
  /// set_estimation() says; exact when noiseless without shots), kept for the next
  /// estimated_grad_log_prob(s, …). Draws from `rng`. Throws as probabilities().
  void estimated_probabilities(const Eigen::VectorXd& s, Rng& rng, Eigen::VectorXd& probabilities);
  /// Lemma 3's estimator of ∇log π(a|s): the expectations and π~ of the preceding
  /// estimated_probabilities(s, …) and the derivatives by the parameter-shift rule,
  /// every one of the 2·num_trainable_ops shifted circuits measured as set (R shots each;
  /// exact shifts when noiseless without shots: then equal to grad_log_prob() to
  /// rounding). Returns log π~(a|s). Throws std::logic_error unless
  /// estimated_probabilities() was called last with this s and these parameters,
  /// std::out_of_range for a bad action, std::domain_error where π~(a|s) = 0 (RAW).
  double estimated_grad_log_prob(const Eigen::VectorXd& s, int action, Rng& rng,
                                 Eigen::VectorXd& gradient);
  /// Circuits measured per estimated step (π~ and its gradient): 1 + 2·num_trainable_ops.
  long circuits_per_step() const noexcept;
  /// Measurement settings per circuit: 1 for diagonal observables (every Z string from
  /// the same computational-basis shots); with X or Y letters, the qubit-wise commuting
  /// groups of the non-diagonal strings plus one Z setting when there are diagonal
  /// ones. Each setting is measured R times, so a step costs R · settings · circuits.
  int measurement_settings() const noexcept;

 protected:
  PqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters, const char* class_name);
  /// The observables measured on every circuit: Z strings (SOFTMAX) or projectors (RAW).
  virtual std::span<const quantum::DiagonalObservable> base_observables() const noexcept = 0;
  /// From estimates `values` of base_observables() (and their Jacobian ∂/∂p of the
  /// circuit parameters, when given) to `out`: expectations and probabilities always;
  /// with a Jacobian also log π(action|s) and ∇log π(action|s). `shots` names the
  /// budget in a RAW-PQC domain error.
  virtual void combine(const Eigen::VectorXd& values, const Eigen::MatrixXd* jacobian, int action,
                       int shots, ShotEstimate& out) const = 0;
  /// Copies the estimation options and the circuit simulation into a clone.
  std::unique_ptr<Policy> with_estimation(std::unique_ptr<PqcPolicy> clone) const;
  /// Estimates of base_observables() followed by the non-diagonal strings (if any) on
  /// the noiseless simulator's current state: exact for shots = 0, else R shots of the
  /// Z setting and of every Pauli setting.
  void measure_state(int shots, Rng& rng, Eigen::VectorXd& values);
  /// base_observables().size() + the number of non-diagonal strings.
  Eigen::Index num_base_values() const noexcept;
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
  quantum::ShotSampler sampler_;
  std::vector<std::uint64_t> outcomes_;
  /// The non-diagonal Pauli strings of a SOFTMAX model (absent for diagonal models):
  /// their values follow those of base_observables() in every values vector.
  std::optional<quantum::PauliMeasurement> paulis_;

 private:
  static constexpr std::size_t unshifted = static_cast<std::size_t>(-1);
  // Estimates of base_observables() on the circuit with op `op` shifted by `shift`
  // (unshifted: the forward state), measured as estimation_ says.
  void estimate_base(std::size_t op, double shift, Rng& rng, Eigen::VectorXd& values);

  EstimationOptions estimation_;
  CircuitSimulation simulation_ = CircuitSimulation::op_by_op;
  std::optional<quantum::NoisyTrajectorySimulator> noisy_;
  Eigen::VectorXd estimated_values_;  // of the last estimated_probabilities()
  Eigen::VectorXd estimated_input_;
  bool estimated_ = false;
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

  /// π(·|s_b) for `batch` inputs (`inputs`: batch rows of input_dim() values) into
  /// `probabilities` (batch rows of num_actions()): one vectorised run
  /// (quantum::BatchSimulator) for diagonal observables on at most
  /// quantum::max_batch_qubits qubits simulated op by op, else row by row; row b equals
  /// probabilities(s_b) bit for bit. Throws std::invalid_argument on a size mismatch or a
  /// non-finite input.
  void probabilities_batch(std::span<const double> inputs, std::size_t batch,
                           std::span<double> probabilities);
  /// log π(a_b|s_b) into `log_probs` and ∇log π(a_b|s_b) into `gradients` (rows of
  /// num_parameters()) for every row b of `inputs` (actions.size() rows): one batched
  /// forward and one batched adjoint pass, λ_b = M_b|ψ_b> with M_b = β(O_a - Σ π O_a')
  /// per row, as probabilities_batch() chooses; row b equals grad_log_prob(s_b, a_b)
  /// bit for bit. Throws as probabilities_batch(), std::out_of_range for a bad action.
  void grad_log_prob_batch(std::span<const double> inputs, std::span<const int> actions,
                           std::span<double> log_probs, std::span<double> gradients);

 protected:
  std::span<const quantum::DiagonalObservable> base_observables() const noexcept override {
    return z_strings_;
  }
  void combine(const Eigen::VectorXd& values, const Eigen::MatrixXd* jacobian, int action,
               int shots, ShotEstimate& out) const override;

 private:
  struct Term {
    int action, mask, weight;
    double coefficient;
  };
  void compute_expectations();  // from the current state into z_values_ and o_values_
  void o_from_z();              // o_values_ from z_values_ and the weights
  // After compute_expectations(): π into probabilities_, ∂/∂w into `gradient` (resized,
  // circuit part left to the adjoint pass), M's Z coefficients into alpha_ and its
  // diagonal into diagonal_; returns log π(action).
  double prepare_backward(int action, Eigen::VectorXd& gradient);
  // Checks `inputs` (batch rows), runs them all on batch_ and writes every row's Z-string
  // values into batch_z_ (row-major); `where` names the method in messages.
  void run_batch(std::span<const double> inputs, std::size_t batch, const char* where);
  bool batchable() const noexcept;
  std::optional<quantum::BatchSimulator> batch_;  // built on first batched use
  std::vector<double> batch_z_, batch_values_, batch_diagonals_, batch_gradients_;
  Eigen::VectorXd row_input_, row_gradient_;
  void softmax_from_o(Eigen::VectorXd& probabilities) const;
  std::vector<quantum::DiagonalObservable> z_strings_;  // one per distinct Z string
  std::vector<Term> terms_;  // mask: index into [Z strings…, paulis_ strings…]
  std::optional<quantum::StateVector> m_psi_;  // λ = M|ψ> of a non-diagonal backward pass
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

 protected:
  std::span<const quantum::DiagonalObservable> base_observables() const noexcept override {
    return projectors_;
  }
  void combine(const Eigen::VectorXd& values, const Eigen::MatrixXd* jacobian, int action,
               int shots, ShotEstimate& out) const override;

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
