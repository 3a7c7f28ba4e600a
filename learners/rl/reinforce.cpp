#include "pqrl/learners/rl/reinforce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/json_read.hpp"
#include "pqrl/core/parallel.hpp"

namespace pqrl::learners::rl {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void bad_config(const std::string& what) {
  throw std::invalid_argument("trainer config: " + what);
}

constexpr const char* checkpoint_format = "pqrl-reinforce-checkpoint-1";

// Stream ids of the children of the master seed.
constexpr std::uint64_t master_stream = 1;
// Stream of an episode's action seed that seeds its measurements (parameter-shift path):
// derived, not drawn, so the master sequence — and every exact run — stays as it was.
constexpr std::uint64_t measurement_stream = 1;

bool estimated(const TrainerConfig& c) { return c.gradient == GradientMethod::parameter_shift; }

}  // namespace

std::string_view gradient_method_name(GradientMethod method) noexcept {
  return method == GradientMethod::adjoint ? "adjoint" : "parameter-shift";
}

GradientMethod parse_gradient_method(std::string_view name) {
  if (name == "adjoint") return GradientMethod::adjoint;
  if (name == "parameter-shift") return GradientMethod::parameter_shift;
  throw std::invalid_argument(
      fmt::format("gradient method '{}' (expected adjoint or parameter-shift)", name));
}

void validate(const TrainerConfig& c) {
  if (c.episodes < 1) bad_config(fmt::format("episodes {} must be at least 1", c.episodes));
  if (c.episodes > max_episodes)
    bad_config(fmt::format("episodes {} above the limit {}", c.episodes, max_episodes));
  if (c.batch_size < 1) bad_config(fmt::format("batch_size {} must be at least 1", c.batch_size));
  if (!(c.gamma >= 0.0 && c.gamma <= 1.0))
    bad_config(fmt::format("gamma {} outside [0, 1]", c.gamma));
  if (!(c.final_beta > 0.0) || !std::isfinite(c.final_beta)) {
    bad_config(fmt::format("final_beta {} must be positive and finite", c.final_beta));
  }
  if (c.threads < 1) bad_config(fmt::format("threads {} must be at least 1", c.threads));
  if (c.threads > max_threads)
    bad_config(fmt::format("threads {} above the limit {}", c.threads, max_threads));
  if (c.max_episode_steps < 1)
    bad_config(fmt::format("max_episode_steps {} must be at least 1", c.max_episode_steps));
  for (Eigen::Index i = 0; i < c.observation_scale.size(); ++i) {
    if (!(c.observation_scale[i] != 0.0) || !std::isfinite(c.observation_scale[i])) {
      bad_config(fmt::format("observation_scale[{}] = {} must be finite and non-zero", i,
                             c.observation_scale[i]));
    }
  }
  const auto& e = c.estimation;
  if (e.shots < 0 || e.shots > max_shots)
    bad_config(fmt::format("shots {} outside [0, {}] (0: exact expectations)", e.shots, max_shots));
  if (e.trajectories < 1 || e.trajectories > max_trajectories) {
    bad_config(fmt::format("trajectories {} outside [1, {}]", e.trajectories, max_trajectories));
  }
  for (const auto& group : c.fixed_groups) {
    if (group.empty()) bad_config("fixed_groups holds an empty group name");
  }
  quantum::check_noise_model(e.noise, "trainer config: noise");
  const bool noisy = !e.noise.noiseless();
  // An exact gradient beside finite shots or noise would silently be the wrong answer.
  if (c.gradient == GradientMethod::adjoint && e.shots > 0) {
    bad_config(fmt::format(
        "gradient 'adjoint' (exact) cannot be combined with shots = {}; use 'parameter-shift'",
        e.shots));
  }
  if (c.gradient == GradientMethod::adjoint && noisy) {
    bad_config(
        fmt::format("gradient 'adjoint' (noiseless) cannot be combined with noise '{}'; use "
                    "'parameter-shift'",
                    e.noise.to_string()));
  }
  if (e.trajectories != 1 && !(noisy && e.shots == 0)) {
    bad_config(
        fmt::format("trajectories {} apply only under noise without shots (with shots, "
                    "every shot is one trajectory)",
                    e.trajectories));
  }
}

nlohmann::json to_json_without_estimation(const TrainerConfig& c) {
  nlohmann::json rates = nlohmann::json::object();
  for (const auto& [name, rate] : c.learning_rates) rates[name] = rate;
  return {{"episodes", c.episodes},
          {"batch_size", c.batch_size},
          {"gamma", c.gamma},
          {"final_beta", c.final_beta},
          {"baseline", c.baseline},
          {"standardize_returns", c.standardize_returns},
          {"default_learning_rate", c.default_learning_rate},
          {"learning_rates", rates},
          {"adam",
           {{"beta1", c.adam.beta1},
            {"beta2", c.adam.beta2},
            {"epsilon", c.adam.epsilon},
            {"amsgrad", c.adam.amsgrad}}},
          {"observation_scale", to_json_array(c.observation_scale)},
          {"seed", c.seed},
          {"max_episode_steps", c.max_episode_steps}};
}

namespace {
// The parameter-shift path's fields, present only on it: exact runs keep their run.json,
// settings hash and checkpoints.
nlohmann::json with_estimation(nlohmann::json j, const TrainerConfig& c) {
  if (!estimated(c)) return j;
  j["gradient"] = std::string(gradient_method_name(c.gradient));
  j["shots"] = c.estimation.shots;
  j["noise"] = c.estimation.noise.to_string();
  j["trajectories"] = c.estimation.trajectories;
  return j;
}
}  // namespace

nlohmann::json to_json(const TrainerConfig& c) {
  nlohmann::json j = with_estimation(to_json_without_estimation(c), c);
  // Present only when some group is fixed: runs training every group keep their run.json,
  // settings hash and checkpoints.
  if (!c.fixed_groups.empty()) j["fixed_groups"] = c.fixed_groups;
  // Likewise only when fused: op-by-op runs keep their run.json and settings hash.
  if (c.simulation != policies::CircuitSimulation::op_by_op)
    j["simulator"] = std::string(policies::circuit_simulation_name(c.simulation));
  return j;
}

TrainerConfig trainer_config_from_json(const nlohmann::json& j, std::string_view context) {
  const std::string where(context);
  JsonFields f(j, where);
  TrainerConfig c;
  c.episodes = f.required<long>("episodes");
  c.batch_size = f.required<int>("batch_size");
  c.gamma = f.required<double>("gamma");
  c.final_beta = f.required<double>("final_beta");
  c.baseline = f.required<bool>("baseline");
  c.standardize_returns = f.required<bool>("standardize_returns");
  c.default_learning_rate = f.required<double>("default_learning_rate");
  c.learning_rates = f.required<std::map<std::string, double>>("learning_rates");
  JsonFields adam(f.required_child("adam"), where, "adam");
  c.adam.beta1 = adam.required<double>("beta1");
  c.adam.beta2 = adam.required<double>("beta2");
  c.adam.epsilon = adam.required<double>("epsilon");
  c.adam.amsgrad = adam.required<bool>("amsgrad");
  adam.finish();
  c.observation_scale = f.required<Eigen::VectorXd>("observation_scale");
  c.seed = f.required<std::uint64_t>("seed");
  c.max_episode_steps = f.required<int>("max_episode_steps");
  std::string gradient;
  if (f.read("gradient", gradient)) {
    c.gradient = with_json_context(where, [&] { return parse_gradient_method(gradient); });
    c.estimation.shots = f.required<int>("shots", 0, max_shots);
    c.estimation.noise = with_json_context(
        where, [&] { return quantum::NoiseModel::parse(f.required<std::string>("noise")); });
    c.estimation.trajectories = f.required<int>("trajectories", 1, max_trajectories);
  }
  if (f.has("fixed_groups")) {
    const auto groups = f.required<std::vector<std::string>>("fixed_groups");
    // Written only when non-empty, so [] would not read back as written.
    if (groups.empty()) f.fail("fixed_groups", "is empty (leave it out: every group trains)");
    for (const auto& group : groups) {
      if (!c.fixed_groups.insert(group).second)
        f.fail("fixed_groups", fmt::format("lists '{}' twice", group));
    }
  }
  std::string simulator;
  if (f.read("simulator", simulator)) {
    // Written only when fused, so "op-by-op" would not read back as written.
    if (simulator == "op-by-op")
      f.fail("simulator", "is 'op-by-op' (leave it out: that is the default)");
    if (simulator != "fused")
      f.fail("simulator", fmt::format("is '{}', not one of op-by-op, fused", simulator));
    c.simulation = policies::CircuitSimulation::fused;
  }
  f.finish();
  with_json_context(where, [&] {
    validate(c);
    return 0;
  });
  return c;
}

std::vector<double> discounted_returns(const std::vector<double>& rewards, double gamma) {
  std::vector<double> g(rewards.size());
  double running = 0.0;
  for (std::size_t t = rewards.size(); t-- > 0;) {
    running = rewards[t] + gamma * running;
    g[t] = running;
  }
  return g;
}

std::string curve_csv(const std::vector<EpisodeRecord>& curve, long long shots_per_step) {
  std::string out = "episode,return,length,mean_last_10,beta,wall_seconds";
  out += shots_per_step > 0 ? ",shots\n" : "\n";
  for (const auto& r : curve) {
    out += fmt::format("{},{},{},{},{},{}", r.episode, r.episode_return, r.length, r.mean_last_10,
                       r.beta, r.wall_seconds);
    out += shots_per_step > 0 ? fmt::format(",{}\n", r.length * shots_per_step) : "\n";
  }
  return out;
}

nlohmann::json read_checkpoint(const std::filesystem::path& file) {
  nlohmann::json ck = parse_json_file(file, "checkpoint");
  const std::string where = json_file_source(file, "checkpoint");
  if (!ck.is_object()) {
    pqrl::detail::json_fail(
        where, fmt::format("expected a JSON object, not {}", pqrl::detail::json_excerpt(ck)));
  }
  if (ck.value("format", nlohmann::json()) != checkpoint_format) {
    pqrl::detail::json_fail(
        where, fmt::format("field 'format' must be \"{}\", not {}", checkpoint_format,
                           pqrl::detail::json_excerpt(ck.value("format", nlohmann::json()))));
  }
  return ck;
}

/// Per-thread buffers (no allocation per step once warm).
struct ReinforceTrainer::Worker {
  Policy* policy = nullptr;
  // The same policy as a PQC policy on the parameter-shift path, else null.
  policies::PqcPolicy* pqc = nullptr;
  envs::Env* env = nullptr;
  Eigen::VectorXd probabilities;
  std::vector<Eigen::VectorXd> step_gradients;  // ∇ log π(a_t|s_t), reused across episodes
};

/// One episode of the current batch: its seeds in, its trajectory and gradient out.
struct ReinforceTrainer::EpisodeSlot {
  std::uint64_t env_seed = 0;
  std::uint64_t action_seed = 0;
  std::vector<Eigen::VectorXd> states;  // scaled observations s_t
  std::vector<int> actions;
  std::vector<double> rewards;
  std::vector<double> targets;  // G_t (standardised when configured): what the baseline fits
  Eigen::VectorXd gradient;     // Σ_t ∇ log π(a_t|s_t) (G_t − b_t)
};

ReinforceTrainer::ReinforceTrainer(const envs::Env& env, const Policy& policy, TrainerConfig config)
    : config_(std::move(config)),
      adam_(Eigen::VectorXd::Zero(policy.num_parameters()), config_.adam),
      baseline_(std::max<Eigen::Index>(policy.input_dim(), 1)),
      master_(derive_seed(config_.seed, master_stream)) {
  validate(config_);
  const Eigen::Index obs_dim = env.observation_space().dim();
  if (obs_dim != policy.input_dim()) {
    throw std::invalid_argument(
        fmt::format("REINFORCE: {} observes {} components but the policy takes {}", env.id(),
                    obs_dim, policy.input_dim()));
  }
  if (env.num_actions() != policy.num_actions()) {
    throw std::invalid_argument(fmt::format("REINFORCE: {} has {} actions but the policy has {}",
                                            env.id(), env.num_actions(), policy.num_actions()));
  }
  if (config_.observation_scale.size() != 0 && config_.observation_scale.size() != obs_dim) {
    throw std::invalid_argument(
        fmt::format("REINFORCE: observation_scale has {} entries, expected {}",
                    config_.observation_scale.size(), obs_dim));
  }
  adam_ = Adam(learning_rates_for(policy.parameter_groups(), policy.num_parameters(),
                                  config_.learning_rates, config_.default_learning_rate),
               config_.adam);
  const auto groups = policy.parameter_groups();
  for (const auto& name : config_.fixed_groups) {
    const auto it = std::find_if(groups.begin(), groups.end(),
                                 [&](const ParameterGroup& g) { return g.name == name; });
    if (it == groups.end()) {
      std::string names;
      for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
      throw std::invalid_argument(fmt::format(
          "REINFORCE: fixed group '{}': the policy has no parameter group '{}' (groups: {})", name,
          name, names));
    }
    fixed_.push_back(*it);
  }
  for (int w = 0; w < config_.threads; ++w) {
    policies_.push_back(policy.clone());
    envs_.push_back(env.clone());
    auto worker = std::make_unique<Worker>();
    worker->policy = policies_.back().get();
    if (estimated(config_)) {
      worker->pqc = dynamic_cast<policies::PqcPolicy*>(worker->policy);
      if (worker->pqc == nullptr) {
        throw std::invalid_argument(
            "REINFORCE: gradient 'parameter-shift' (shots, noise) needs a PQC policy; the DNN "
            "policy has no circuit");
      }
      worker->pqc->set_estimation(config_.estimation);
      circuits_per_step_ = worker->pqc->circuits_per_step();
      settings_per_circuit_ = worker->pqc->measurement_settings();
    }
    // The configuration decides how the clones simulate (it is what run.json and the
    // checkpoints record), whatever the policy handed in was set to.
    if (auto* pqc = dynamic_cast<policies::PqcPolicy*>(worker->policy)) {
      pqc->set_simulation(config_.simulation);
    } else if (config_.simulation != policies::CircuitSimulation::op_by_op) {
      throw std::invalid_argument(
          fmt::format("REINFORCE: simulator '{}' needs a PQC policy; the DNN policy has no circuit",
                      policies::circuit_simulation_name(config_.simulation)));
    }
    worker->env = envs_.back().get();
    workers_.push_back(std::move(worker));
  }
  clock_start_ = now_seconds();
}

ReinforceTrainer::~ReinforceTrainer() = default;

long ReinforceTrainer::num_batches() const {
  return (config_.episodes + config_.batch_size - 1) / config_.batch_size;
}

double ReinforceTrainer::beta_for_batch(long k) const {
  const long n = num_batches();
  if (n <= 1) return config_.final_beta;
  return 1.0 + (config_.final_beta - 1.0) * static_cast<double>(k) / static_cast<double>(n - 1);
}

void ReinforceTrainer::run_episode(Worker& worker, EpisodeSlot& slot) {
  Policy& policy = *worker.policy;
  envs::Env& env = *worker.env;
  Rng rng(slot.action_seed);
  Rng measurement_rng(derive_seed(slot.action_seed, measurement_stream));
  slot.states.clear();
  slot.actions.clear();
  slot.rewards.clear();
  Eigen::VectorXd obs = env.reset(slot.env_seed);
  const bool scaled = config_.observation_scale.size() != 0;
  // ∇ log π(a_t|s_t) is taken right after sampling a_t, while the policy still holds
  // the forward pass of s_t (PQC policies cache it), and kept until the returns are known.
  std::size_t t = 0;
  for (; t < static_cast<std::size_t>(config_.max_episode_steps); ++t) {
    Eigen::VectorXd s =
        scaled ? Eigen::VectorXd(obs.cwiseQuotient(config_.observation_scale)) : obs;
    if (worker.step_gradients.size() <= t) worker.step_gradients.emplace_back();
    if (worker.pqc != nullptr) {
      // π~ from the measured circuit, the action drawn from it, then ∇log π~ from the
      // shifted circuits (Lemma 3's estimator).
      worker.pqc->estimated_probabilities(s, measurement_rng, worker.probabilities);
      const int action = sample_categorical(
          rng, std::span<const double>(worker.probabilities.data(),
                                       static_cast<std::size_t>(worker.probabilities.size())));
      worker.pqc->estimated_grad_log_prob(s, action, measurement_rng, worker.step_gradients[t]);
      slot.actions.push_back(action);
    } else {
      const int action = sample_action(policy, s, rng, worker.probabilities);
      policy.grad_log_prob(s, action, worker.step_gradients[t]);
      slot.actions.push_back(action);
    }
    const int action = slot.actions.back();
    envs::StepResult step = env.step(action);
    slot.states.push_back(std::move(s));
    slot.rewards.push_back(step.reward);
    if (step.done()) {
      ++t;
      break;
    }
    obs = std::move(step.observation);
  }

  std::vector<double> g = discounted_returns(slot.rewards, config_.gamma);
  if (config_.standardize_returns && !g.empty()) {
    double mean = 0.0;
    for (double x : g) mean += x;
    mean /= static_cast<double>(g.size());
    double var = 0.0;
    for (double x : g) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / static_cast<double>(g.size()));
    for (double& x : g) x = (x - mean) / (sd + 1e-8);
  }
  // Summed in step order, elementwise: the result does not depend on which worker ran it.
  slot.gradient = Eigen::VectorXd::Zero(policy.num_parameters());
  for (std::size_t k = 0; k < t; ++k) {
    const double b =
        config_.baseline ? baseline_.predict(slot.states[k], static_cast<int>(k)) : 0.0;
    slot.gradient += (g[k] - b) * worker.step_gradients[k];
  }
  slot.targets = std::move(g);
}

TrainingDiverged::TrainingDiverged(std::string what, std::string group, Eigen::Index index,
                                   long batch, long episodes, double value)
    : std::runtime_error(fmt::format(
          "training diverged: the {} of parameter group '{}' (entry {}) became {} at batch {} "
          "(after {} episodes)",
          what, group, index, value, batch, episodes)),
      quantity_(std::move(what)),
      group_(std::move(group)),
      batch_(batch) {}

namespace {

// Throws TrainingDiverged naming the group of the first non-finite entry of `values`.
void check_finite(const Eigen::VectorXd& values, const char* what, const Policy& policy, long batch,
                  long episodes) {
  if (values.allFinite()) return;
  Eigen::Index i = 0;
  while (std::isfinite(values[i])) ++i;
  for (const auto& g : policy.parameter_groups()) {
    if (i >= g.offset && i < g.offset + g.size)
      throw TrainingDiverged(what, g.name, i - g.offset, batch, episodes, values[i]);
  }
  throw TrainingDiverged(what, "parameters", i, batch, episodes, values[i]);
}

}  // namespace

BatchReport ReinforceTrainer::train_batch() {
  if (finished()) throw std::logic_error("REINFORCE: training has finished");
  const Rng master_before = master_;  // restored when the batch diverges
  const double beta_before = policies_.front()->has_beta() ? policies_.front()->beta() : 1.0;
  const long batch = batches_done_;
  const int count =
      static_cast<int>(std::min<long>(config_.batch_size, config_.episodes - episodes_done_));
  Policy& master_policy = *policies_.front();
  const bool with_beta = master_policy.has_beta();
  const double beta = with_beta ? beta_for_batch(batch) : 1.0;
  for (auto& p : policies_) {
    if (p.get() != &master_policy) p->set_parameters(master_policy.parameters());
    if (with_beta) p->set_beta(beta);
  }

  // Seeds in episode order, before any episode runs: independent of the thread count.
  std::vector<EpisodeSlot> slots(static_cast<std::size_t>(count));
  for (auto& slot : slots) {
    slot.env_seed = master_();
    slot.action_seed = master_();
  }

  parallel_for(slots.size(), config_.threads, [&](std::size_t i, int w) {
    run_episode(*workers_[static_cast<std::size_t>(w)], slots[i]);
  });

  // Gradient of the batch mean, summed in episode order.
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(master_policy.num_parameters());
  for (const auto& slot : slots) gradient += slot.gradient;
  gradient /= static_cast<double>(count);
  // Fixed groups: a zero gradient keeps Adam's moments at 0, so the step is exactly 0.
  for (const auto& g : fixed_) gradient.segment(g.offset, g.size).setZero();
  // A diverged batch keeps nothing: checked on copies before the trainer changes.
  Eigen::VectorXd params = master_policy.parameters();
  Adam next = adam_;
  try {
    check_finite(gradient, "gradient", master_policy, batch + 1, episodes_done_);
    next.ascend(params, gradient);
    check_finite(params, "parameters", master_policy, batch + 1, episodes_done_);
  } catch (const TrainingDiverged&) {
    master_ = master_before;
    if (with_beta) master_policy.set_beta(beta_before);
    throw;
  }
  adam_ = std::move(next);
  master_policy.set_parameters(params);

  if (config_.baseline) {
    Eigen::Index rows = 0;
    for (const auto& slot : slots) rows += static_cast<Eigen::Index>(slot.states.size());
    Eigen::MatrixXd x(rows, baseline_.num_features());
    Eigen::VectorXd y(rows);
    Eigen::VectorXd phi;
    Eigen::Index r = 0;
    for (const auto& slot : slots) {
      for (std::size_t t = 0; t < slot.states.size(); ++t, ++r) {
        baseline_.features(slot.states[t], static_cast<int>(t), phi);
        x.row(r) = phi.transpose();
        y[r] = slot.targets[t];
      }
    }
    baseline_.fit(x, y);
  }

  const double wall = wall_offset_ + (now_seconds() - clock_start_);
  for (const auto& slot : slots) {
    EpisodeRecord rec;
    rec.episode = episodes_done_ + 1;
    for (double x : slot.rewards) rec.episode_return += x;
    rec.length = static_cast<int>(slot.rewards.size());
    rec.beta = beta;
    rec.wall_seconds = wall;
    curve_.push_back(rec);
    const std::size_t n = std::min<std::size_t>(10, curve_.size());
    double sum = 0.0;
    for (std::size_t k = curve_.size() - n; k < curve_.size(); ++k) sum += curve_[k].episode_return;
    curve_.back().mean_last_10 = sum / static_cast<double>(n);
    ++episodes_done_;
  }
  ++batches_done_;
  return BatchReport{episodes_done_, config_.episodes,   curve_.back().mean_last_10, shots_used(),
                     wall,           std::move(gradient)};
}

long long ReinforceTrainer::shots_used() const noexcept {
  long long steps = 0;
  for (const auto& r : curve_) steps += r.length;
  return steps * shots_per_step();
}

void ReinforceTrainer::run(const RunOptions& options) {
  const bool checkpointing =
      options.checkpoint_every_batches > 0 && !options.checkpoint_file.empty();
  long done_here = 0;
  while (!finished() && (options.max_batches <= 0 || done_here < options.max_batches)) {
    const BatchReport report = train_batch();
    ++done_here;
    if (checkpointing && (batches_done_ % options.checkpoint_every_batches == 0 || finished())) {
      pqrl::write_file_atomically(options.checkpoint_file,
                                  checkpoint_json(options.run_description).dump());
      if (!options.curve_file.empty())
        pqrl::write_file_atomically(options.curve_file, curve_csv(curve_, shots_per_step()));
    }
    if (options.on_batch) options.on_batch(report);
  }
}

nlohmann::json ReinforceTrainer::checkpoint_json(const nlohmann::json& run_description) const {
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& r : curve_) {
    curve.push_back(
        {r.episode, r.episode_return, r.length, r.mean_last_10, r.beta, r.wall_seconds});
  }
  const auto& st = master_.state();
  const Policy& p = policy();
  return {
      {"format", checkpoint_format},
      {"config", to_json(config_)},
      {"run", run_description},
      {"episodes_done", episodes_done_},
      {"batches_done", batches_done_},
      {"parameters", to_json_array(p.parameters())},
      {"beta", p.beta()},
      {"optimizer", adam_.state_json()},
      {"rng_state", {st[0], st[1], st[2], st[3]}},
      {"baseline", to_json_array(baseline_.coefficients())},
      {"wall_seconds", wall_offset_ + (now_seconds() - clock_start_)},
      {"curve_columns", {"episode", "return", "length", "mean_last_10", "beta", "wall_seconds"}},
      {"curve", curve}};
}

void ReinforceTrainer::restore(const nlohmann::json& ck, std::string_view context) {
  const std::string where(context);
  JsonFields f(ck, where);
  if (f.required<std::string>("format") != checkpoint_format) {
    f.fail("format", fmt::format("must be \"{}\", not {}", checkpoint_format,
                                 pqrl::detail::json_excerpt(ck.at("format"))));
  }
  const nlohmann::json mine = to_json(config_);
  const nlohmann::json& theirs = f.required_child("config");
  if (!theirs.is_object()) pqrl::detail::json_wrong_type(where, "config", "an object", theirs);
  for (auto it = mine.begin(); it != mine.end(); ++it) {
    if (!theirs.contains(it.key()) || theirs.at(it.key()) != it.value()) {
      pqrl::detail::json_fail(
          where, fmt::format("checkpoint was written with {} = {}, this run has {}", it.key(),
                             theirs.contains(it.key()) ? theirs.at(it.key()).dump() : "nothing",
                             it.value().dump()));
    }
  }
  for (const auto& item : theirs.items()) {
    if (!mine.contains(item.key()))
      pqrl::detail::json_fail(where, fmt::format("unknown field 'config.{}'", item.key()));
  }
  (void)f.child("run");            // the caller's description, read by the caller
  (void)f.child("curve_columns");  // documentation of the rows
  Policy& master_policy = *policies_.front();
  const auto params = f.required<Eigen::VectorXd>("parameters");
  if (params.size() != master_policy.num_parameters()) {
    f.fail("parameters", fmt::format("has {} entries, the policy has {}", params.size(),
                                     master_policy.num_parameters()));
  }
  const auto st = f.required<std::array<std::uint64_t, 4>>("rng_state");
  if (st == std::array<std::uint64_t, 4>{}) f.fail("rng_state", "is all zero (not a valid state)");
  const double beta = f.required<double>("beta");
  if (!(beta > 0.0) || !std::isfinite(beta)) f.fail("beta", "must be positive and finite");
  Adam adam = adam_;
  adam.restore_state(f.required_child("optimizer"), where);
  LinearBaseline baseline = baseline_;
  const auto coefficients = f.required<Eigen::VectorXd>("baseline");
  if (coefficients.size() != baseline_.num_features()) {
    f.fail("baseline", fmt::format("has {} entries, expected {}", coefficients.size(),
                                   baseline_.num_features()));
  }
  baseline.set_coefficients(coefficients);
  const long episodes_done = f.required<long>("episodes_done", 0, config_.episodes);
  // Every batch but the last has batch_size episodes, and each takes one Adam step.
  const long batches_expected = (episodes_done + config_.batch_size - 1) / config_.batch_size;
  const long batches_done = f.required<long>("batches_done", 0, num_batches());
  if (batches_done != batches_expected) {
    f.fail("batches_done", fmt::format("= {} does not match {} episodes in batches of {}",
                                       batches_done, episodes_done, config_.batch_size));
  }
  if (adam.steps() != batches_done) {
    f.fail("optimizer", fmt::format("has taken {} steps, the checkpoint {} batches", adam.steps(),
                                    batches_done));
  }
  const double wall_seconds = f.required<double>("wall_seconds");
  if (!(wall_seconds >= 0.0) || !std::isfinite(wall_seconds))
    f.fail("wall_seconds", "must be finite and >= 0");
  const nlohmann::json& rows = f.required_child("curve");
  if (!rows.is_array()) pqrl::detail::json_wrong_type(where, "curve", "an array", rows);
  if (static_cast<long>(rows.size()) != episodes_done) {
    pqrl::detail::json_fail(
        where, fmt::format("checkpoint says {} episodes done but its curve has {}", episodes_done,
                           rows.size()));
  }
  std::vector<EpisodeRecord> curve;
  curve.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string path = fmt::format("curve[{}]", i);
    const auto& row = rows[i];
    if (!row.is_array() || row.size() != 6)
      pqrl::detail::json_wrong_type(where, path, "an array of 6 entries", row);
    EpisodeRecord r;
    r.episode = read_json_value<long>(row[0], where, path + "[0]");
    if (r.episode != static_cast<long>(i) + 1)
      pqrl::detail::json_fail(where,
                              fmt::format("field '{}[0]' = {} must be {}", path, r.episode, i + 1));
    r.episode_return = read_json_value<double>(row[1], where, path + "[1]");
    r.length = read_json_value<int>(row[2], where, path + "[2]");
    r.mean_last_10 = read_json_value<double>(row[3], where, path + "[3]");
    r.beta = read_json_value<double>(row[4], where, path + "[4]");
    r.wall_seconds = read_json_value<double>(row[5], where, path + "[5]");
    curve.push_back(r);
  }
  f.finish();
  // Everything checked: commit.
  master_policy.set_parameters(params);
  if (master_policy.has_beta()) master_policy.set_beta(beta);
  master_ = Rng::from_state(st);
  adam_ = adam;
  baseline_ = baseline;
  curve_ = std::move(curve);
  episodes_done_ = episodes_done;
  batches_done_ = batches_done;
  wall_offset_ = wall_seconds;
  clock_start_ = now_seconds();
}

}  // namespace pqrl::learners::rl
