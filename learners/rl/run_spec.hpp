#pragma once
/// \file
/// A training run as the paper sets it up: the settings of Tables 2–3 per environment
/// and model (learning rate per parameter group, batch size, γ, final β, baseline,
/// observation scaling, the preset's depth), the overrides a user may give, and the
/// one value (`RunSpec`) that describes the run completely. `paper_run_spec` resolves a
/// request into a spec; `make_env` and `make_policy` build what the trainer needs, so a
/// library user gets the same run as `pqrl train` from the same seed:
///
///   RunRequest request{.env = "CartPole-v1", .model = "softmax", .episodes = 200, .seed = 1};
///   const RunSpec spec = paper_run_spec(request);
///   auto env = make_env(spec);
///   auto policy = make_policy(spec, *env);
///   ReinforceTrainer trainer(*env, *policy, spec.trainer);
///   trainer.run();
///
/// Seeds: the run's seed S gives the policy initialisation derive_seed(S, 0) and the
/// trainer derive_seed(S, 1). `to_json(spec)` is the "run" object of run.json and of
/// every checkpoint (format "pqrl-train-run-1"), so a resumed run is rebuilt exactly.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/envs/env.hpp"
#include "pqrl/learners/policies/pqc_model.hpp"
#include "pqrl/learners/policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::learners::rl {

/// One row of Tables 2–3: the presets of an environment and its hyperparameters, plus
/// our observation scaling (see learners/rl/README.md).
struct PaperSettings {
  /// Environment id (envs::env_ids()).
  std::string env;
  /// SOFTMAX-PQC preset of the environment.
  std::string softmax_preset;
  /// RAW-PQC preset; empty where the paper has no RAW-PQC agent. SL-PQC and
  /// Cliffwalk-PQC have no row in Tables 2–3 but RAW-PQC agents in Fig. 9: their preset is
  /// the generating PQC's family and they take the SOFTMAX row's α_φ, α_λ, γ, batch size.
  std::string raw_preset;
  /// Learning rates α_φ (also used for trainable entangling angles θ), α_w, α_λ.
  double lr_phi = 0.01, lr_w = 0.1, lr_lambda = 0.1;
  /// Discount γ.
  double gamma = 1.0;
  /// Final β of the linear annealing from 1.
  double final_beta = 1.0;
  /// Episodes per gradient step.
  int batch_size = 10;
  /// Value-function baseline on or off.
  bool baseline = false;
  /// Componentwise divisor of the observations (empty: none).
  std::vector<double> observation_scale;
  /// SOFTMAX-PQC preset of Sec. 3.2's agents whose observable weights stay fixed (empty:
  /// softmax_preset). Acrobot's: [Z0, Z0Z1, Z1] (Table 3's caption).
  std::string fixed_weights_preset;
};

/// The environments the paper trains on, in a fixed order.
const std::vector<PaperSettings>& paper_settings();
/// The row of `env`; throws std::invalid_argument naming the id and the known ones.
const PaperSettings& paper_settings(const std::string& env);

/// Default number of CognitiveRadio channels (= qubits of its preset) of a training run.
constexpr int default_radio_channels = 2;
/// Default MountainCar-v0 reward of a training run: the paper's height reward.
constexpr const char* default_mountain_car_reward = "height";

/// What a user asks for; every unset optional takes the paper's value for `env`.
struct RunRequest {
  /// Environment id (one of paper_settings()).
  std::string env;
  /// "softmax", "raw" (the environment's preset of that kind), "dnn", or a preset name
  /// (learners::policies::preset_names()). Ignored when `pqc_model` is set.
  std::string model = "softmax";
  /// An explicit PQC model (e.g. read from a model file) instead of a preset.
  std::optional<policies::PqcModel> pqc_model;
  /// Depth of a preset (0: the preset's own).
  int depth = 0;
  /// CognitiveRadio: number of channels n = qubits of the preset (unset: 2).
  std::optional<int> channels;
  /// Number of training episodes.
  long episodes = 1000;
  /// Seed of the run.
  std::uint64_t seed = 0;
  /// Overrides of Tables 2–3.
  std::optional<int> batch_size;
  std::optional<double> gamma;
  std::optional<double> final_beta;
  std::optional<bool> baseline;
  /// Learning rate per group; merged over the paper's.
  std::map<std::string, double> learning_rates;
  /// Observation divisor; an empty vector means none (unset: the paper's scaling).
  std::optional<std::vector<double>> observation_scale;
  bool standardize_returns = false;
  bool amsgrad = false;
  /// MountainCar-v0 reward, "height" (default) or "standard".
  std::optional<std::string> reward;
  /// Time limit override.
  std::optional<int> max_steps;
  /// SL-PQC / Cliffwalk-PQC: seed of the generating PQC and label margin.
  std::uint64_t pqc_seed = 0;
  std::optional<double> margin;
  /// DNN: hidden widths and activation.
  std::vector<int> hidden = {16, 16, 16, 16};
  std::string activation = "relu";
  /// Checkpoint every this many batches (≥ 1).
  int checkpoint_every_batches = 10;
  /// Finite shots per circuit (≥ 1; unset: exact expectations). Implies the
  /// parameter-shift gradient.
  std::optional<int> shots;
  /// Noise on every circuit (unset or noiseless: none). Implies the parameter-shift
  /// gradient; the policy then runs on the trajectory simulator.
  std::optional<quantum::NoiseModel> noise;
  /// Under noise without shots: trajectories averaged per circuit (unset: 1).
  std::optional<int> trajectories;
  /// Gradient method (unset: parameter-shift with shots or noise, else adjoint). An
  /// explicit adjoint with shots or noise is refused, never answered exactly.
  std::optional<GradientMethod> gradient;
  /// PQC: keep the encoding weights λ at their initial value 1 (Sec. 3.2, Fig. 6: "fixed
  /// λ"); the group "lambda" then takes no Adam step (TrainerConfig::fixed_groups).
  bool fixed_lambda = false;
  /// SOFTMAX-PQC: keep the observable weights w at their initial value 1 (Sec. 3.2); with
  /// `model` = "softmax" the environment's fixed_weights_preset is used.
  bool fixed_weights = false;
  /// PQC: how the noiseless circuit is run (TrainerConfig::simulation): op by op (the
  /// default, bit for bit) or fused (faster from 8 qubits, equal to rounding).
  policies::CircuitSimulation simulation = policies::CircuitSimulation::op_by_op;
};

/// The environment of a run (the "env" object of the run description).
struct EnvSpec {
  std::string id;
  /// MountainCar-v0 only: "height" or "standard".
  std::optional<std::string> reward;
  std::optional<int> max_steps;
  /// SL-PQC / Cliffwalk-PQC only.
  std::optional<std::uint64_t> pqc_seed;
  std::optional<double> margin;
  /// CognitiveRadio only.
  std::optional<int> channels;
};

/// The policy of a run: a PQC model (with the preset it came from, if any) or a DNN.
struct ModelSpec {
  /// True for a DNN policy, false for a PQC policy.
  bool dnn = false;
  /// PQC: the preset name, or nullopt for a model given explicitly.
  std::optional<std::string> preset;
  /// PQC: the model.
  policies::PqcModel pqc;
  /// DNN: hidden widths and activation name.
  std::vector<int> hidden;
  std::string activation;
};

/// Everything that fixes a run's results (thread count aside).
struct RunSpec {
  EnvSpec env;
  ModelSpec model;
  /// The trainer's configuration; trainer.seed = derive_seed(seed, 1).
  TrainerConfig trainer;
  /// The run's seed and the policy-initialisation seed derive_seed(seed, 0).
  std::uint64_t seed = 0;
  std::uint64_t init_seed = 0;
  /// Checkpoint every this many batches.
  int checkpoint_every_batches = 10;
};

/// Resolves a request with the paper's settings of its environment. Throws
/// std::invalid_argument naming the bad value (unknown environment or model, an option
/// for another environment, a bad trainer setting).
RunSpec paper_run_spec(const RunRequest& request);

/// The run description ("pqrl-train-run-1"): env, model, trainer, seeds, checkpointing.
nlohmann::json to_json(const RunSpec& spec);
/// 8 hex digits of the FNV-1a hash of to_json(spec).dump(): every setting of the run
/// enters it (the seed included), so runs differing in any setting get different
/// hashes. Names the default run folder of `pqrl train`.
std::string run_settings_hash(const RunSpec& spec);
/// Inverse of to_json(RunSpec), every field read through JsonFields (core/json_read.hpp):
/// throws std::invalid_argument "CONTEXT: …" for another format, a missing, mistyped,
/// fractional or out-of-range field (no number is narrowed), an unknown field, or bad
/// values (those of the model and trainer readers included, and fixed groups the model
/// lacks, as check_fixed_groups()).
RunSpec run_spec_from_json(const nlohmann::json& json, std::string_view context = "training run");

/// Throws std::invalid_argument "CONTEXT: …" unless every group of spec.trainer.fixed_groups
/// is a parameter group of the run's model, and when fixing w would leave a SOFTMAX-PQC
/// whose actions all measure the same observable (its policy would stay uniform).
void check_fixed_groups(const RunSpec& spec, std::string_view context = "training run");

/// The run's environment. Throws std::invalid_argument for bad options.
std::unique_ptr<envs::Env> make_env(const RunSpec& spec);
/// The run's policy for `env`, initialised from spec.init_seed.
std::unique_ptr<Policy> make_policy(const RunSpec& spec, const envs::Env& env);
/// The policy's parameters by group (PQC: phi, theta, lambda, w; DNN: weights).
nlohmann::json parameters_json(const RunSpec& spec, const Policy& policy);

}  // namespace pqrl::learners::rl
