#pragma once
/// \file
/// REINFORCE (Monte-Carlo policy gradient, Williams 1992) as the paper trains its
/// agents: batches of episodes, discount γ, an optional linear value-function
/// baseline, Adam with one learning rate per parameter group, and β annealed
/// linearly from 1 to a final β over the batches.
///
/// The update of batch k (B episodes, step t of episode i, G = discounted return):
///   g = (1/B) Σ_i Σ_t ∇θ log π(a_t|s_t) · (G_t − b(s_t, t)),   θ ← Adam-ascent(θ, g).
///
/// Determinism: one master generator (seeded from TrainerConfig::seed) draws, in
/// episode order, an environment seed and an action seed for every episode before
/// the batch runs; each episode's gradient is summed in its own slot and the slots
/// are added in episode order. The learning curve is therefore identical bit for bit
/// for any number of threads, and a run resumed from a checkpoint ends exactly where
/// the uninterrupted run does.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policy.hpp"
#include "pqrl/learners/rl/adam.hpp"
#include "pqrl/learners/rl/baseline.hpp"

namespace pqrl::learners::rl {

/// The most episodes a run accepts: a checkpoint holds the whole learning curve
/// (about 100 bytes an episode), and one million episodes keep it well inside the
/// 256 MiB that checkpoints are read with (JsonLimits), so every run stays resumable.
constexpr long max_episodes = 1'000'000;

/// The most shots per circuit a run accepts (a CartPole step measures 177 circuits).
constexpr int max_shots = 10'000'000;
/// The most noisy trajectories averaged per circuit.
constexpr int max_trajectories = 100'000;

/// How ∇log π is computed: the adjoint pass (exact expectations only) or the
/// parameter-shift rule (PQC policies; the only method with finite shots or noise).
enum class GradientMethod { adjoint, parameter_shift };
/// "adjoint", "parameter-shift".
std::string_view gradient_method_name(GradientMethod method) noexcept;
/// Inverse of gradient_method_name(); throws std::invalid_argument naming the value.
GradientMethod parse_gradient_method(std::string_view name);

/// Hyperparameters of a REINFORCE run (defaults: the paper's CartPole SOFTMAX-PQC row,
/// with a single learning rate).
struct TrainerConfig {
  /// Total number of episodes, in [1, max_episodes].
  long episodes = 1000;
  /// Episodes per gradient step (≥ 1); the last batch may be shorter.
  int batch_size = 10;
  /// Discount γ in [0, 1].
  double gamma = 1.0;
  /// β at the last batch; β goes linearly from 1 (first batch) to this value.
  /// Ignored for policies without β.
  double final_beta = 1.0;
  /// Subtract the linear value-function baseline (fitted on the previous batches).
  bool baseline = false;
  /// Standardise each episode's returns to mean 0, std 1 (the TensorFlow Quantum
  /// tutorial's trick; off in the paper's tables).
  bool standardize_returns = false;
  /// Learning rate of every parameter group not named in `learning_rates`.
  double default_learning_rate = 0.01;
  /// Learning rate per parameter-group name ("phi", "theta", "lambda", "w", "weights").
  std::map<std::string, double> learning_rates;
  /// Adam's constants.
  AdamConfig adam;
  /// Componentwise divisor of the observations before they reach the policy (empty:
  /// none). The policy and the baseline see s / observation_scale.
  Eigen::VectorXd observation_scale;
  /// Master seed of the run.
  std::uint64_t seed = 0;
  /// Worker threads for the episodes of a batch, in [1, max_threads] (core/parallel.hpp);
  /// results do not depend on it.
  int threads = 1;
  /// Safety cap on episode length for environments without a time limit: an episode
  /// reaching it is cut (treated as truncated). ≥ 1.
  int max_episode_steps = 100000;
  /// Gradient method. parameter_shift measures π and ∇log π as `estimation` says (PQC
  /// policies only); adjoint requires the default (exact, noiseless) estimation.
  GradientMethod gradient = GradientMethod::adjoint;
  /// Shots (0: exact expectations, else in [1, max_shots]), noise and trajectories (in
  /// [1, max_trajectories]; other than 1 only under noise without shots) of the
  /// parameter-shift path.
  policies::EstimationOptions estimation;
  /// How PQC policies run their noiseless circuits (policies::CircuitSimulation): op by
  /// op (the default: bit for bit, absent from to_json) or fused (the Euler pass from
  /// quantum::euler_min_qubits; equal to rounding, so a different run: part of the run's
  /// identity). The trainer sets it on its clones of a PQC policy, whatever the policy
  /// handed in was set to. Refused for a DNN policy.
  policies::CircuitSimulation simulation = policies::CircuitSimulation::op_by_op;
  /// Parameter groups kept at their initial values ("lambda": Sec. 3.2's fixed λ; "w":
  /// fixed observable weights). Their entries of every batch gradient are set to 0 before
  /// Adam, so Adam's moments of them stay 0 and their step is exactly 0 (BatchReport's
  /// gradient shows the zeros). Empty (the default, absent from to_json): every group
  /// trains. Each must name a group of the policy (checked by the trainer).
  std::set<std::string> fixed_groups;
};

/// Throws std::invalid_argument naming the first bad field of `config` (an empty name in
/// fixed_groups included).
void validate(const TrainerConfig& config);
/// The configuration as JSON (stored in checkpoints to refuse a mismatched resume).
nlohmann::json to_json(const TrainerConfig& config);
/// Inverse of to_json() (threads = 1: the thread count is not part of a run's
/// identity); validates. Throws std::invalid_argument "CONTEXT: …" naming the field
/// for missing, unknown, mistyped or out-of-range fields (integers are never narrowed).
TrainerConfig trainer_config_from_json(const nlohmann::json& json,
                                       std::string_view context = "trainer config");

/// Training diverged: a batch's gradient, or the parameters after its Adam step, hold a
/// non-finite value (e.g. a learning rate of 1e308). Thrown by train_batch() before
/// anything of that batch is kept: the trainer stays at the previous batch, so the
/// last checkpoint written holds finite parameters. A std::runtime_error (not bad
/// input: the settings are valid, the run they give is not).
class TrainingDiverged : public std::runtime_error {
 public:
  /// `what` is "gradient" or "parameters"; `group` the parameter group ("w", "phi", …),
  /// `index` the entry within it; `batch` the 1-based batch, `episodes` the episodes
  /// done before it.
  TrainingDiverged(std::string what, std::string group, Eigen::Index index, long batch,
                   long episodes, double value);
  /// "gradient" or "parameters".
  const std::string& quantity() const noexcept { return quantity_; }
  /// The parameter group holding the first non-finite entry.
  const std::string& group() const noexcept { return group_; }
  /// The 1-based batch (Adam step) at which it happened.
  long batch() const noexcept { return batch_; }

 private:
  std::string quantity_, group_;
  long batch_ = 0;
};

/// One row of the learning curve.
struct EpisodeRecord {
  /// 1-based episode number.
  long episode = 0;
  /// Undiscounted sum of rewards.
  double episode_return = 0.0;
  /// Number of steps.
  int length = 0;
  /// Mean return of the last min(10, episode) episodes, this one included.
  double mean_last_10 = 0.0;
  /// β used for this episode (1 for policies without β).
  double beta = 1.0;
  /// Wall-clock seconds of training when the episode's batch finished (a resumed
  /// run continues the count of the checkpoint).
  double wall_seconds = 0.0;
};

/// What one trained batch reports.
struct BatchReport {
  long episodes_done = 0;
  long episodes_total = 0;
  double mean_last_10 = 0.0;
  /// Shots measured so far in the run (0 without finite shots).
  long long shots_used = 0;
  double wall_seconds = 0.0;
  /// The gradient estimate g of the batch (before Adam; 0 in the fixed groups).
  Eigen::VectorXd gradient;
};

/// Options of ReinforceTrainer::run.
struct RunOptions {
  /// Write a checkpoint every this many batches (0: never) ...
  int checkpoint_every_batches = 0;
  /// ... to this file (atomically).
  std::filesystem::path checkpoint_file;
  /// With every checkpoint, the learning curve as curve_csv() to this file (empty: none).
  std::filesystem::path curve_file;
  /// Extra JSON stored under "run" in every checkpoint (e.g. the command line).
  nlohmann::json run_description;
  /// Called after every batch (after its checkpoint, if one is due): progress lines,
  /// custom logging, early stopping by throwing.
  std::function<void(const BatchReport&)> on_batch;
  /// Stop after this many batches of this call (≤ 0: run to the end).
  long max_batches = 0;
};

/// REINFORCE trainer owning a copy of the policy and the environment.
class ReinforceTrainer {
 public:
  /// Clones `env` and `policy` (one copy per worker). Throws std::invalid_argument
  /// for a bad config, mismatched observation/input lengths or action counts, and
  /// learning rates or fixed groups naming groups the policy lacks.
  ReinforceTrainer(const envs::Env& env, const Policy& policy, TrainerConfig config);
  ~ReinforceTrainer();
  ReinforceTrainer(const ReinforceTrainer&) = delete;
  ReinforceTrainer& operator=(const ReinforceTrainer&) = delete;

  /// Runs the next batch and applies its Adam step; returns its report.
  /// Throws std::logic_error when training is already finished, and TrainingDiverged
  /// (leaving the trainer as it was before the batch) when the gradient or the updated
  /// parameters are not finite.
  BatchReport train_batch();
  /// Trains until finished (or options.max_batches), writing checkpoints as asked.
  /// A final checkpoint is written when checkpointing is on and the run ends.
  void run(const RunOptions& options = {});

  /// Whether all episodes have been run.
  bool finished() const { return episodes_done_ >= config_.episodes; }
  long episodes_done() const { return episodes_done_; }
  long batches_done() const { return batches_done_; }
  /// Total number of batches: ceil(episodes / batch_size).
  long num_batches() const;
  /// β of batch k: 1 + (final_beta − 1)·k / (num_batches − 1) (1 batch: final_beta).
  double beta_for_batch(long k) const;

  /// The learning curve so far.
  const std::vector<EpisodeRecord>& curve() const { return curve_; }
  /// Circuits measured per environment step: 1 + 2·(trainable ops) on the
  /// parameter-shift path (π~ and the two shifted circuits of every trainable op), 0 on
  /// the adjoint path.
  long circuits_per_step() const noexcept { return circuits_per_step_; }
  /// Measurement settings per circuit (PqcPolicy::measurement_settings(): 1 unless the
  /// observables have X or Y letters; 0 on the adjoint path).
  int settings_per_circuit() const noexcept { return settings_per_circuit_; }
  /// Shots per environment step: shots × settings_per_circuit() × circuits_per_step() (0
  /// without finite shots).
  long long shots_per_step() const noexcept {
    return static_cast<long long>(config_.estimation.shots) * settings_per_circuit_ *
           circuits_per_step_;
  }
  /// Shots measured by the episodes so far: Σ_episodes length × shots_per_step().
  long long shots_used() const noexcept;
  /// The policy being trained (its parameters are the current ones).
  const Policy& policy() const { return *policies_.front(); }
  const TrainerConfig& config() const { return config_; }
  const Adam& optimizer() const { return adam_; }
  const LinearBaseline& baseline() const { return baseline_; }

  /// Everything needed to continue: config, parameters, β, optimizer state, master
  /// RNG state, baseline, counters, curve; `run_description` is stored under "run".
  nlohmann::json checkpoint_json(const nlohmann::json& run_description = nullptr) const;
  /// Continues from a checkpoint_json() taken by a trainer of the same configuration
  /// (threads may differ); all or nothing. Throws std::invalid_argument "CONTEXT: …"
  /// when the configuration or the parameter count differs, and for a tampered
  /// checkpoint: unknown, missing or mistyped fields, episodes_done outside [0,
  /// episodes] or not its curve's length, batches_done not ceil(episodes_done /
  /// batch_size), an optimizer with t < 0, another step count or a negative second
  /// moment, non-finite values.
  void restore(const nlohmann::json& checkpoint, std::string_view context = "checkpoint");

 private:
  struct Worker;
  struct EpisodeSlot;

  void run_episode(Worker& worker, EpisodeSlot& slot);

  TrainerConfig config_;
  std::vector<std::unique_ptr<Policy>> policies_;  // one per worker, [0] is the master copy
  std::vector<std::unique_ptr<envs::Env>> envs_;
  std::vector<std::unique_ptr<Worker>> workers_;
  Adam adam_;
  LinearBaseline baseline_;
  Rng master_;
  long episodes_done_ = 0;
  long batches_done_ = 0;
  double wall_offset_ = 0.0;  // seconds carried over from a checkpoint
  double clock_start_ = 0.0;  // steady clock at construction/restore
  long circuits_per_step_ = 0;
  int settings_per_circuit_ = 0;
  std::vector<ParameterGroup> fixed_;  // the policy's groups named in config_.fixed_groups
  std::vector<EpisodeRecord> curve_;
};

/// Discounted returns G_t = Σ_{k ≥ t} γ^{k−t} r_k of one episode's rewards.
std::vector<double> discounted_returns(const std::vector<double>& rewards, double gamma);

/// The learning curve as CSV: a header "episode,return,length,mean_last_10,beta,wall_seconds"
/// and one row per episode (numbers in their shortest round-trip form). With
/// shots_per_step > 0 a last column "shots" holds each episode's shots (length ×
/// shots_per_step).
std::string curve_csv(const std::vector<EpisodeRecord>& curve, long long shots_per_step = 0);

/// Reads a checkpoint file with parse_json_file (size and depth limits) and checks its
/// format; throws std::runtime_error when unreadable, std::invalid_argument naming the
/// file when not JSON, too large or too deep, or not a checkpoint.
nlohmann::json read_checkpoint(const std::filesystem::path& file);

}  // namespace pqrl::learners::rl
