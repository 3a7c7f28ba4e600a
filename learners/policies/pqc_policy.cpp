#include "pqrl/learners/policies/pqc_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pqrl/quantum/parameter_shift.hpp"

namespace pqrl::learners::policies {

namespace {

const PqcModel& checked_kind(const PqcModel& model, PolicyKind kind, const char* class_name) {
  if (model.kind != kind) {
    throw std::invalid_argument(
        fmt::format("{}: model of kind '{}'", class_name, policy_kind_name(model.kind)));
  }
  return model;
}

}  // namespace

Eigen::VectorXd initial_parameters(const PqcModel& model, Rng& rng, const PqcInit& init) {
  const PqcLayout l = layout_of(model);
  Eigen::VectorXd p(l.total);
  for (Eigen::Index i = 0; i < l.phi_size; ++i)
    p[l.phi_offset + i] = uniform(rng, init.phi_low, init.phi_high);
  for (Eigen::Index i = 0; i < l.theta_size; ++i)
    p[l.theta_offset + i] = uniform(rng, init.theta_low, init.theta_high);
  p.segment(l.lambda_offset, l.lambda_size).setConstant(init.lambda);
  p.segment(l.w_offset, l.w_size).setConstant(init.w);
  return p;
}

// ---- PqcPolicy -------------------------------------------------------------------

PqcPolicy::PqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters,
                     const char* class_name)
    : model_(model),
      layout_(layout_of(model)),
      class_name_(class_name),
      simulator_(build_circuit(model)),
      adjoint_(model.qubits),
      diagonal_(std::size_t{1} << model.qubits, 0.0),
      sampler_(model.qubits) {
  set_parameters(parameters);
}

std::string_view circuit_simulation_name(CircuitSimulation simulation) noexcept {
  return simulation == CircuitSimulation::fused ? "fused" : "op-by-op";
}

CircuitSimulation parse_circuit_simulation(std::string_view name) {
  if (name == "op-by-op") return CircuitSimulation::op_by_op;
  if (name == "fused") return CircuitSimulation::fused;
  throw std::invalid_argument(
      fmt::format("circuit simulation '{}' is not one of op-by-op, fused", name));
}

void PqcPolicy::set_simulation(CircuitSimulation simulation) {
  if (simulation == simulation_) return;
  quantum::SimulatorOptions options;  // op by op
  if (simulation == CircuitSimulation::fused) options = quantum::fastest_options(model_.qubits, 1);
  quantum::Circuit circuit = simulator_.circuit();
  simulator_ = quantum::Simulator(std::move(circuit), options);
  simulator_.bind_parameters(
      std::span<const double>(parameters_.data(), static_cast<std::size_t>(layout_.circuit_size)));
  simulation_ = simulation;
  cached_ = false;
  estimated_ = false;
}

void check_estimation(const EstimationOptions& options, std::string_view what) {
  if (options.shots < 0)
    throw std::invalid_argument(fmt::format("{}: shots {} must be >= 0", what, options.shots));
  if (options.trajectories < 1) {
    throw std::invalid_argument(
        fmt::format("{}: trajectories {} must be at least 1", what, options.trajectories));
  }
  quantum::check_noise_model(options.noise, what);
}

void PqcPolicy::set_estimation(const EstimationOptions& options) {
  check_estimation(options, class_name_);
  if (paulis_ && !options.noise.noiseless()) {
    // Refused, not approximated: the trajectory simulator samples in the computational
    // basis only, so X/Y terms under noise would need the basis rotation inside the noisy
    // circuit, which pqrl does not have (a documented limit: learners/policies/README.md).
    throw std::invalid_argument(fmt::format(
        "{}: noise '{}' with non-diagonal observables (X or Y letters) is not supported",
        class_name_, options.noise.to_string()));
  }
  estimation_ = options;
  noisy_.reset();
  estimated_ = false;
  if (!options.noise.noiseless()) {
    noisy_.emplace(simulator_.circuit(), options.noise);
    noisy_->bind_parameters(std::span<const double>(
        parameters_.data(), static_cast<std::size_t>(layout_.circuit_size)));
    cached_ = false;  // the next forward() binds the input to both simulators
  }
}

long PqcPolicy::circuits_per_step() const noexcept {
  return 1 + 2 * static_cast<long>(quantum::num_trainable_ops(simulator_.circuit()));
}

int PqcPolicy::measurement_settings() const noexcept {
  if (!paulis_) return 1;
  return static_cast<int>(paulis_->settings().size()) + (base_observables().empty() ? 0 : 1);
}

Eigen::Index PqcPolicy::num_base_values() const noexcept {
  return static_cast<Eigen::Index>(base_observables().size() +
                                   (paulis_ ? paulis_->strings().size() : 0));
}

void PqcPolicy::measure_state(int shots, Rng& rng, Eigen::VectorXd& values) {
  const auto observables = base_observables();
  const auto count = static_cast<Eigen::Index>(observables.size());
  values.resize(num_base_values());
  const std::span<double> tail(values.data() + count,
                               static_cast<std::size_t>(values.size() - count));
  if (shots > 0) {
    // The Z setting (skipped only when a Pauli model has no diagonal strings).
    if (!paulis_ || count > 0) {
      sampler_.sample(simulator_.state(), shots, rng, outcomes_);
      for (Eigen::Index k = 0; k < count; ++k)
        values[k] =
            quantum::estimate_diagonal(outcomes_, observables[static_cast<std::size_t>(k)].span());
    }
    if (paulis_) paulis_->estimate(simulator_.state(), shots, rng, tail);
  } else {
    for (Eigen::Index k = 0; k < count; ++k) {
      values[k] = quantum::expectation_diagonal(simulator_.state(),
                                                observables[static_cast<std::size_t>(k)].span());
    }
    if (paulis_) paulis_->exact(simulator_.state(), tail);
  }
}

std::unique_ptr<Policy> PqcPolicy::with_estimation(std::unique_ptr<PqcPolicy> clone) const {
  clone->set_simulation(simulation_);
  if (!(estimation_ == EstimationOptions{})) clone->set_estimation(estimation_);
  return clone;
}

void PqcPolicy::estimate_base(std::size_t op, double shift, Rng& rng, Eigen::VectorXd& values) {
  if (noisy_) {
    // Diagonal observables only: set_estimation() refuses noise for Pauli models.
    const auto observables = base_observables();
    const auto count = static_cast<Eigen::Index>(observables.size());
    values.resize(count);
    const int shots = estimation_.shots;
    if (op == unshifted) {
      noisy_->clear_shift();
    } else {
      noisy_->set_shift(op, shift);
    }
    if (shots > 0) {
      noisy_->sample(shots, rng, outcomes_);
      for (Eigen::Index k = 0; k < count; ++k)
        values[k] =
            quantum::estimate_diagonal(outcomes_, observables[static_cast<std::size_t>(k)].span());
    } else {
      noisy_->expectations(observables, estimation_.trajectories, rng, values);
    }
    noisy_->clear_shift();
    return;
  }
  if (op != unshifted) {
    simulator_.run_shifted(op, shift);
    cached_ = false;  // the state is no longer U(p, s)|0…0>
  }
  measure_state(estimation_.shots, rng, values);
}

void PqcPolicy::estimated_probabilities(const Eigen::VectorXd& s, Rng& rng,
                                        Eigen::VectorXd& probabilities) {
  forward(s, "estimated_probabilities");
  estimate_base(unshifted, 0.0, rng, estimated_values_);
  ShotEstimate e;
  combine(estimated_values_, nullptr, -1, estimation_.shots, e);
  probabilities = e.probabilities;
  estimated_input_ = s;
  estimated_ = true;
}

double PqcPolicy::estimated_grad_log_prob(const Eigen::VectorXd& s, int action, Rng& rng,
                                          Eigen::VectorXd& gradient) {
  check_action(action, "estimated_grad_log_prob");
  if (!estimated_ || estimated_input_.size() != s.size() || estimated_input_ != s) {
    throw std::logic_error(fmt::format(
        "{}: estimated_grad_log_prob needs estimated_probabilities of the same input first",
        class_name_));
  }
  // Binds s (the chain factors of the encoding angles read the simulator's input).
  forward(s, "estimated_grad_log_prob");
  Eigen::MatrixXd jacobian;
  quantum::parameter_shift_jacobian(
      simulator_, num_base_values(),
      [&](std::size_t op, double shift, Eigen::VectorXd& values) {
        estimate_base(op, shift, rng, values);
      },
      jacobian);
  ShotEstimate e;
  combine(estimated_values_, &jacobian, action, estimation_.shots, e);
  gradient = std::move(e.grad_log_prob);
  return e.log_prob;
}

void PqcPolicy::set_parameters(const Eigen::VectorXd& parameters) {
  if (parameters.size() != layout_.total) {
    throw std::invalid_argument(fmt::format("{}: {} parameters, the model has {}", class_name_,
                                            parameters.size(), layout_.total));
  }
  parameters_ = parameters;
  const std::span<const double> circuit_parameters(parameters_.data(),
                                                   static_cast<std::size_t>(layout_.circuit_size));
  simulator_.bind_parameters(circuit_parameters);
  if (noisy_) noisy_->bind_parameters(circuit_parameters);
  cached_ = false;
  estimated_ = false;
}

void PqcPolicy::forward(const Eigen::VectorXd& s, const char* where) {
  if (s.size() != model_.qubits) {
    throw std::invalid_argument(
        fmt::format("{}: input of length {}, expected {}", class_name_, s.size(), model_.qubits));
  }
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) {
      throw std::invalid_argument(
          fmt::format("{}: input[{}] = {} is not a finite number", class_name_, i, s[i]));
    }
  }
  const auto bound = simulator_.input();
  if (cached_ && std::equal(bound.begin(), bound.end(), s.data())) return;
  const std::span<const double> input(s.data(), static_cast<std::size_t>(s.size()));
  simulator_.bind_input(input);
  if (noisy_) noisy_->bind_input(input);
  simulator_.run();
  cached_ = true;
}

void PqcPolicy::check_action(int action, const char* where) const {
  if (action < 0 || action >= num_actions()) {
    throw std::out_of_range(
        fmt::format("{}: action {} outside [0, {})", class_name_, action, num_actions()));
  }
}

const quantum::StateVector& PqcPolicy::state(const Eigen::VectorXd& s) {
  forward(s, "state");
  return simulator_.state();
}

// ---- SOFTMAX-PQC -----------------------------------------------------------------

SoftmaxPqcPolicy::SoftmaxPqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters)
    : PqcPolicy(checked_kind(model, PolicyKind::softmax, "SOFTMAX-PQC policy"), parameters,
                "SOFTMAX-PQC policy") {
  std::vector<std::uint64_t> masks;
  std::vector<std::string> paulis;       // the distinct non-diagonal strings
  std::vector<std::size_t> pauli_terms;  // terms_ indices whose mask indexes `paulis`
  for (std::size_t a = 0; a < model_.observables.size(); ++a) {
    for (const auto& t : model_.observables[a]) {
      if (!is_diagonal(t)) {
        const std::string p = pauli_string(t, model_.qubits);
        auto it = std::find(paulis.begin(), paulis.end(), p);
        if (it == paulis.end()) it = paulis.insert(paulis.end(), p);
        pauli_terms.push_back(terms_.size());
        terms_.push_back(
            {static_cast<int>(a), static_cast<int>(it - paulis.begin()), t.weight, t.coefficient});
        continue;
      }
      // A "pauli" term of Z and I letters is the Z string on its Z qubits.
      std::vector<int> zs;
      for (std::size_t k = 0; k < t.qubits.size(); ++k)
        if (t.paulis.empty() || t.paulis[k] == 'Z') zs.push_back(t.qubits[k]);
      const std::uint64_t mask = quantum::z_mask(model_.qubits, zs);
      auto it = std::find(masks.begin(), masks.end(), mask);
      if (it == masks.end()) {
        masks.push_back(mask);
        const quantum::ZTerm z{1.0, zs};
        z_strings_.push_back(quantum::DiagonalObservable::z_sum(model_.qubits, std::span(&z, 1)));
        it = masks.end() - 1;
      }
      terms_.push_back(
          {static_cast<int>(a), static_cast<int>(it - masks.begin()), t.weight, t.coefficient});
    }
  }
  // Values are laid out [Z strings…, Pauli strings…].
  for (const std::size_t k : pauli_terms) terms_[k].mask += static_cast<int>(z_strings_.size());
  if (!paulis.empty()) {
    paulis_.emplace(model_.qubits, std::move(paulis));
    m_psi_.emplace(model_.qubits);
  }
  const Eigen::Index values = num_base_values();
  z_values_.resize(values);
  alpha_.resize(values);
  o_values_.resize(num_actions());
  probabilities_.resize(num_actions());
}

void SoftmaxPqcPolicy::compute_expectations() {
  for (std::size_t k = 0; k < z_strings_.size(); ++k) {
    z_values_[static_cast<Eigen::Index>(k)] =
        quantum::expectation_diagonal(simulator_.state(), z_strings_[k].span());
  }
  if (paulis_) {
    const auto count = static_cast<Eigen::Index>(z_strings_.size());
    paulis_->exact(simulator_.state(),
                   std::span<double>(z_values_.data() + count,
                                     static_cast<std::size_t>(z_values_.size() - count)));
  }
  o_from_z();
}

void SoftmaxPqcPolicy::o_from_z() {
  o_values_.setZero();
  for (const Term& t : terms_) {
    const double w = t.weight >= 0 ? parameters_[layout_.w(t.weight)] : 1.0;
    o_values_[t.action] += t.coefficient * w * z_values_[t.mask];
  }
}

void SoftmaxPqcPolicy::softmax_from_o(Eigen::VectorXd& probabilities) const {
  // Stable for any β: subtract the largest logit before exponentiating.
  probabilities.resize(o_values_.size());
  const double top = (model_.beta * o_values_).maxCoeff();
  double sum = 0.0;
  for (Eigen::Index a = 0; a < o_values_.size(); ++a) {
    probabilities[a] = std::exp(model_.beta * o_values_[a] - top);
    sum += probabilities[a];
  }
  probabilities /= sum;
}

void SoftmaxPqcPolicy::expectations(const Eigen::VectorXd& s, Eigen::VectorXd& out) {
  forward(s, "expectations");
  compute_expectations();
  out = o_values_;
}

void SoftmaxPqcPolicy::probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) {
  forward(s, "probabilities");
  compute_expectations();
  softmax_from_o(probabilities);
}

double SoftmaxPqcPolicy::grad_log_prob(const Eigen::VectorXd& s, int action,
                                       Eigen::VectorXd& gradient) {
  check_action(action, "grad_log_prob");
  forward(s, "grad_log_prob");
  compute_expectations();
  const double log_prob = prepare_backward(action, gradient);
  if (!paulis_) {
    adjoint_.gradient(simulator_, diagonal_, circuit_part(gradient));
    return log_prob;
  }
  // Non-diagonal M: λ = M|ψ> = diag·ψ + Σ_j alpha_j P_j|ψ>, then the same adjoint walk.
  const auto psi = simulator_.state().span();
  const auto lam = m_psi_->span();
  for (std::size_t i = 0; i < lam.size(); ++i) lam[i] = diagonal_[i] * psi[i];
  const auto count = static_cast<Eigen::Index>(z_strings_.size());
  const auto& strings = paulis_->observables();
  for (std::size_t j = 0; j < strings.size(); ++j) {
    const double aj = alpha_[count + static_cast<Eigen::Index>(j)];
    if (aj != 0.0) strings[j].apply_add(simulator_.state(), aj, *m_psi_);
  }
  adjoint_.gradient_from_lambda(simulator_, *m_psi_, circuit_part(gradient));
  return log_prob;
}

double SoftmaxPqcPolicy::prepare_backward(int action, Eigen::VectorXd& gradient) {
  softmax_from_o(probabilities_);
  const double beta = model_.beta;
  // log π(a) = β<O_a> - log Σ exp(β<O_a'>)
  const double top = (beta * o_values_).maxCoeff();
  const double log_prob =
      beta * o_values_[action] - top - std::log((beta * o_values_.array() - top).exp().sum());
  gradient.resize(layout_.total);
  gradient.segment(layout_.w_offset, layout_.w_size).setZero();
  // M = β(O_a - Σ_a' π(a') O_a') = Σ_k alpha_k Z_k; ∂/∂w from the same coefficients.
  alpha_.setZero();
  for (const Term& t : terms_) {
    const double coef =
        beta * ((t.action == action ? 1.0 : 0.0) - probabilities_[t.action]) * t.coefficient;
    const double w = t.weight >= 0 ? parameters_[layout_.w(t.weight)] : 1.0;
    alpha_[t.mask] += coef * w;
    if (t.weight >= 0) gradient[layout_.w(t.weight)] += coef * z_values_[t.mask];
  }
  std::fill(diagonal_.begin(), diagonal_.end(), 0.0);
  for (std::size_t k = 0; k < z_strings_.size(); ++k) {
    const double ak = alpha_[static_cast<Eigen::Index>(k)];
    if (ak == 0.0) continue;
    const double* z = z_strings_[k].diagonal().data();
    for (std::size_t i = 0; i < diagonal_.size(); ++i) diagonal_[i] += ak * z[i];
  }
  return log_prob;
}

bool SoftmaxPqcPolicy::batchable() const noexcept {
  // BatchSimulator applies op by op's operations; a fused policy's rows go one by one so
  // that they equal its own single calls bit for bit.
  return !paulis_ && model_.qubits <= quantum::max_batch_qubits &&
         simulation() == CircuitSimulation::op_by_op;
}

void SoftmaxPqcPolicy::run_batch(std::span<const double> inputs, std::size_t batch,
                                 const char* where) {
  const auto d = static_cast<std::size_t>(model_.qubits);
  if (inputs.size() != batch * d) {
    throw std::invalid_argument(fmt::format("{}: {}: {} input values for {} inputs of length {}",
                                            class_name_, where, inputs.size(), batch, d));
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!std::isfinite(inputs[i])) {
      throw std::invalid_argument(fmt::format("{}: {}: input {} [{}] = {} is not a finite number",
                                              class_name_, where, i / d, i % d, inputs[i]));
    }
  }
  if (!batchable()) return;
  if (!batch_) batch_.emplace(simulator_.circuit());
  // Bound on every call (a few sines and cosines): the parameters may have changed.
  batch_->bind_parameters(simulator_.parameters());
  batch_->run(inputs, batch);
  const std::size_t z = z_strings_.size();
  batch_z_.resize(batch * z);
  batch_values_.resize(batch);
  for (std::size_t k = 0; k < z; ++k) {
    batch_->expectations(z_strings_[k].span(), batch_values_);
    for (std::size_t b = 0; b < batch; ++b) batch_z_[b * z + k] = batch_values_[b];
  }
}

void SoftmaxPqcPolicy::probabilities_batch(std::span<const double> inputs, std::size_t batch,
                                           std::span<double> probabilities) {
  const auto a = static_cast<std::size_t>(num_actions());
  if (probabilities.size() != batch * a) {
    throw std::invalid_argument(
        fmt::format("{}: probabilities_batch: output of length {}, expected {} inputs × {} actions",
                    class_name_, probabilities.size(), batch, a));
  }
  run_batch(inputs, batch, "probabilities_batch");
  const auto d = static_cast<std::size_t>(model_.qubits);
  const std::size_t z = z_strings_.size();
  for (std::size_t b = 0; b < batch; ++b) {
    if (batchable()) {
      // The same arithmetic as probabilities(): Z values (bit for bit from the batch),
      // then o_from_z() and softmax_from_o() on the same members.
      for (std::size_t k = 0; k < z; ++k)
        z_values_[static_cast<Eigen::Index>(k)] = batch_z_[b * z + k];
      o_from_z();
      softmax_from_o(probabilities_);
    } else {
      row_input_ =
          Eigen::Map<const Eigen::VectorXd>(inputs.data() + b * d, static_cast<Eigen::Index>(d));
      this->probabilities(row_input_, probabilities_);
    }
    std::copy_n(probabilities_.data(), a, probabilities.data() + b * a);
  }
}

void SoftmaxPqcPolicy::grad_log_prob_batch(std::span<const double> inputs,
                                           std::span<const int> actions,
                                           std::span<double> log_probs,
                                           std::span<double> gradients) {
  const std::size_t batch = actions.size();
  const auto np = static_cast<std::size_t>(layout_.total);
  if (log_probs.size() != batch || gradients.size() != batch * np) {
    throw std::invalid_argument(fmt::format(
        "{}: grad_log_prob_batch: {} log-probabilities and {} gradient values for {} actions "
        "(expected {} and {})",
        class_name_, log_probs.size(), gradients.size(), batch, batch, batch * np));
  }
  for (const int action : actions) check_action(action, "grad_log_prob_batch");
  run_batch(inputs, batch, "grad_log_prob_batch");
  const auto d = static_cast<std::size_t>(model_.qubits);
  if (!batchable()) {
    for (std::size_t b = 0; b < batch; ++b) {
      row_input_ =
          Eigen::Map<const Eigen::VectorXd>(inputs.data() + b * d, static_cast<Eigen::Index>(d));
      log_probs[b] = grad_log_prob(row_input_, actions[b], row_gradient_);
      std::copy_n(row_gradient_.data(), np, gradients.data() + b * np);
    }
    return;
  }
  // Per row, grad_log_prob()'s arithmetic up to the observable M_b; then one adjoint
  // pass for all rows, each with its own M_b.
  const std::size_t z = z_strings_.size(), dim = diagonal_.size();
  const auto nc = static_cast<std::size_t>(layout_.circuit_size);
  batch_diagonals_.resize(batch * dim);
  for (std::size_t b = 0; b < batch; ++b) {
    for (std::size_t k = 0; k < z; ++k)
      z_values_[static_cast<Eigen::Index>(k)] = batch_z_[b * z + k];
    o_from_z();
    log_probs[b] = prepare_backward(actions[b], row_gradient_);
    std::copy_n(row_gradient_.data(), np, gradients.data() + b * np);
    std::copy(diagonal_.begin(), diagonal_.end(), batch_diagonals_.begin() + b * dim);
  }
  batch_gradients_.resize(batch * nc);
  batch_->gradients_per_state(batch_diagonals_, batch_gradients_, {});
  for (std::size_t b = 0; b < batch; ++b)
    std::copy_n(batch_gradients_.data() + b * nc, nc, gradients.data() + b * np);
}

void SoftmaxPqcPolicy::set_beta(double beta) {
  if (!std::isfinite(beta) || !(beta > 0.0)) {
    throw std::invalid_argument(
        fmt::format("SOFTMAX-PQC policy: beta {} (need finite and > 0)", beta));
  }
  model_.beta = beta;
}

std::unique_ptr<Policy> SoftmaxPqcPolicy::clone() const {
  return with_estimation(std::make_unique<SoftmaxPqcPolicy>(model_, parameters_));
}

ShotEstimate SoftmaxPqcPolicy::estimate_with_shots(const Eigen::VectorXd& s, int action, int shots,
                                                   Rng& rng) {
  check_action(action, "estimate_with_shots");
  forward(s, "estimate_with_shots");
  Eigen::MatrixXd jac;  // ∂<P_k>~/∂p
  Eigen::VectorXd z;    // <P_k>~
  if (!paulis_) {
    quantum::shot_parameter_shift_jacobian(simulator_, sampler_, z_strings_, shots, rng, jac, z);
  } else {
    // As shot_parameter_shift_jacobian (shifted circuits first, then the unshifted one),
    // every circuit measured in each of its settings.
    if (shots < 1) {
      throw std::invalid_argument(fmt::format("SOFTMAX-PQC policy: {} shots (need >= 1)", shots));
    }
    quantum::parameter_shift_jacobian(
        simulator_, num_base_values(),
        [&](std::size_t op, double shift, Eigen::VectorXd& values) {
          simulator_.run_shifted(op, shift);
          measure_state(shots, rng, values);
        },
        jac);
    simulator_.run();
    measure_state(shots, rng, z);
  }
  ShotEstimate e;
  combine(z, &jac, action, shots, e);
  return e;
}

void SoftmaxPqcPolicy::combine(const Eigen::VectorXd& z, const Eigen::MatrixXd* jac, int action,
                               int /*shots*/, ShotEstimate& e) const {
  const double beta = model_.beta;
  e.expectations = Eigen::VectorXd::Zero(num_actions());
  for (const Term& t : terms_) {
    const double w = t.weight >= 0 ? parameters_[layout_.w(t.weight)] : 1.0;
    e.expectations[t.action] += t.coefficient * w * z[t.mask];
  }
  const double top = (beta * e.expectations).maxCoeff();
  e.probabilities = (beta * e.expectations.array() - top).exp();
  if (jac != nullptr)
    e.log_prob = beta * e.expectations[action] - top - std::log(e.probabilities.sum());
  e.probabilities /= e.probabilities.sum();
  if (jac == nullptr) return;
  // ∇log π~(a) = β(∇<O_a>~ − Σ_a' π~(a')∇<O_a'>~) (Lemma 3), with ∇<O_a'>~ = Σ_k
  // coefficient·w·∇<Z_k>~ for the circuit parameters and coefficient·<Z_k>~ for w.
  e.grad_log_prob = Eigen::VectorXd::Zero(layout_.total);
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(z.size());
  for (const Term& t : terms_) {
    const double coef =
        beta * ((t.action == action ? 1.0 : 0.0) - e.probabilities[t.action]) * t.coefficient;
    const double w = t.weight >= 0 ? parameters_[layout_.w(t.weight)] : 1.0;
    alpha[t.mask] += coef * w;
    if (t.weight >= 0) e.grad_log_prob[layout_.w(t.weight)] += coef * z[t.mask];
  }
  e.grad_log_prob.head(layout_.circuit_size) = jac->transpose() * alpha;
}

// ---- RAW-PQC ---------------------------------------------------------------------

RawPqcPolicy::RawPqcPolicy(const PqcModel& model, const Eigen::VectorXd& parameters)
    : PqcPolicy(checked_kind(model, PolicyKind::raw, "RAW-PQC policy"), parameters,
                "RAW-PQC policy"),
      label_(std::size_t{1} << model.qubits, -1) {
  for (std::size_t a = 0; a < model_.projectors.size(); ++a) {
    for (const std::uint64_t i : model_.projectors[a]) label_[i] = static_cast<int>(a);
    projectors_.push_back(
        quantum::DiagonalObservable::projector(model_.qubits, model_.projectors[a]));
  }
  values_.resize(num_actions());
}

void RawPqcPolicy::expectations(const Eigen::VectorXd& s, Eigen::VectorXd& out) {
  probabilities(s, out);
}

void RawPqcPolicy::probabilities(const Eigen::VectorXd& s, Eigen::VectorXd& probabilities) {
  forward(s, "probabilities");
  probabilities.resize(num_actions());
  probabilities.setZero();
  const double* a = simulator_.state().real_data();
  for (std::size_t i = 0; i < label_.size(); ++i)
    probabilities[label_[i]] += a[2 * i] * a[2 * i] + a[2 * i + 1] * a[2 * i + 1];
}

double RawPqcPolicy::grad_log_prob(const Eigen::VectorXd& s, int action,
                                   Eigen::VectorXd& gradient) {
  check_action(action, "grad_log_prob");
  probabilities(s, values_);
  const double p = values_[action];
  if (!(p > 0.0)) {
    throw std::domain_error(
        fmt::format("RAW-PQC policy: pi({}|s) = <P_{}> = {}, log pi undefined", action, action, p));
  }
  const double inv = 1.0 / p;
  for (std::size_t i = 0; i < label_.size(); ++i) diagonal_[i] = label_[i] == action ? inv : 0.0;
  gradient.resize(layout_.total);
  adjoint_.gradient(simulator_, diagonal_, circuit_part(gradient));
  return std::log(p);
}

std::unique_ptr<Policy> RawPqcPolicy::clone() const {
  return with_estimation(std::make_unique<RawPqcPolicy>(model_, parameters_));
}

ShotEstimate RawPqcPolicy::estimate_with_shots(const Eigen::VectorXd& s, int action, int shots,
                                               Rng& rng) {
  check_action(action, "estimate_with_shots");
  forward(s, "estimate_with_shots");
  Eigen::MatrixXd jac;
  Eigen::VectorXd values;
  quantum::shot_parameter_shift_jacobian(simulator_, sampler_, projectors_, shots, rng, jac,
                                         values);
  ShotEstimate e;
  combine(values, &jac, action, shots, e);
  return e;
}

void RawPqcPolicy::combine(const Eigen::VectorXd& values, const Eigen::MatrixXd* jac, int action,
                           int shots, ShotEstimate& e) const {
  e.expectations = values;
  e.probabilities = values;
  if (jac == nullptr) return;
  const double p = values[action];
  if (!(p > 0.0)) {
    throw std::domain_error(
        fmt::format("RAW-PQC policy: estimated pi({}|s) = 0 "
                    "from {} shots, log pi undefined",
                    action, shots));
  }
  e.log_prob = std::log(p);
  e.grad_log_prob = Eigen::VectorXd::Zero(layout_.total);
  e.grad_log_prob.head(layout_.circuit_size) = jac->row(action).transpose() / p;
}

// ---- factories -------------------------------------------------------------------

std::unique_ptr<PqcPolicy> make_pqc_policy(const PqcModel& model,
                                           const Eigen::VectorXd& parameters) {
  if (model.kind == PolicyKind::softmax)
    return std::make_unique<SoftmaxPqcPolicy>(model, parameters);
  return std::make_unique<RawPqcPolicy>(model, parameters);
}

std::unique_ptr<learners::Policy> make_pqc_policy(const PqcModel& model, Rng& init_rng,
                                                  const PqcInit& init) {
  return make_pqc_policy(model, initial_parameters(model, init_rng, init));
}

}  // namespace pqrl::learners::policies
