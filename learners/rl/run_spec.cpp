#include "pqrl/learners/rl/run_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "pqrl/core/json_read.hpp"
#include "pqrl/core/random.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"

namespace pqrl::learners::rl {

namespace {

namespace policies = learners::policies;
constexpr const char* run_format = "pqrl-train-run-1";

[[noreturn]] void bad_run(const std::string& what) {
  throw std::invalid_argument("training run: " + what);
}

}  // namespace

const std::vector<PaperSettings>& paper_settings() {
  constexpr double pi = std::numbers::pi;
  // Tables 2–3 (learning rates [φ, w, λ], γ, final β, batch size, baseline) and our
  // observation scaling of the classic-control environments.
  static const std::vector<PaperSettings> table = {
      {"CartPole-v1",
       "cartpole-softmax",
       "cartpole-raw",
       0.01,
       0.1,
       0.1,
       1.0,
       1.0,
       10,
       false,
       {2.4, 2.5, 0.21, 2.5},
       ""},
      {"MountainCar-v0",
       "mountaincar-softmax",
       "mountaincar-raw",
       0.01,
       0.1,
       0.01,
       1.0,
       1.5,
       10,
       true,
       {1.2, 0.07},
       ""},
      {"Acrobot-v1",
       "acrobot-softmax",
       "acrobot-raw",
       0.01,
       0.1,
       0.1,
       1.0,
       1.0,
       10,
       true,
       {1, 1, 1, 1, 4 * pi, 9 * pi},
       "acrobot-softmax-fixed-w"},
      {"SL-PQC", "sl-pqc-softmax", "sl-pqc-raw", 0.01, 0.1, 0.01, 0.9, 1.0, 10, false, {}, ""},
      {"Cliffwalk-PQC",
       "cliffwalk-pqc-softmax",
       "cliffwalk-pqc-raw",
       0.01,
       0.1,
       0.1,
       0.9,
       1.0,
       10,
       false,
       {},
       ""},
      {"CognitiveRadio", "cognitive-radio-softmax", "", 0.01, 0.1, 0.1, 0.9, 1.0, 1, false, {}, ""},
  };
  return table;
}

const PaperSettings& paper_settings(const std::string& env) {
  for (const auto& row : paper_settings()) {
    if (row.env == env) return row;
  }
  std::string ids;
  for (const auto& row : paper_settings()) ids += (ids.empty() ? "" : ", ") + row.env;
  throw std::invalid_argument(fmt::format("train: unknown environment '{}' (one of {})", env, ids));
}

RunSpec paper_run_spec(const RunRequest& r) {
  const PaperSettings& d = paper_settings(r.env);
  RunSpec spec;
  spec.env.id = r.env;
  if (r.env == "MountainCar-v0") {
    const std::string reward = r.reward.value_or(default_mountain_car_reward);
    envs::parse_mountain_car_reward(reward);  // validates
    spec.env.reward = reward;
  } else if (r.reward) {
    bad_run(fmt::format("the reward option applies to MountainCar-v0 only, not {}", r.env));
  }
  spec.env.max_steps = r.max_steps;
  if (r.env == "SL-PQC" || r.env == "Cliffwalk-PQC") {
    spec.env.pqc_seed = r.pqc_seed;
    spec.env.margin = r.margin;
  }
  if (r.env == "CognitiveRadio") {
    spec.env.channels = r.channels.value_or(default_radio_channels);
  } else if (r.channels) {
    bad_run(fmt::format("channels apply to CognitiveRadio only, not {}", r.env));
  }

  std::map<std::string, double> rates;
  bool has_beta = true;
  if (!r.pqc_model && r.model == "dnn") {
    policies::parse_activation(r.activation);  // validates
    spec.model.dnn = true;
    spec.model.hidden = r.hidden;
    spec.model.activation = r.activation;
    rates = {{"weights", 0.01}};
  } else {
    if (r.pqc_model) {
      if (r.depth != 0) bad_run("a depth applies to presets, not to an explicit model");
      spec.model.pqc = *r.pqc_model;
    } else {
      std::string preset;
      if (r.model == "softmax") {
        preset = r.fixed_weights && !d.fixed_weights_preset.empty() ? d.fixed_weights_preset
                                                                    : d.softmax_preset;
      } else if (r.model == "raw") {
        if (d.raw_preset.empty())
          throw std::invalid_argument(
              fmt::format("train: the paper has no RAW-PQC preset for {}", r.env));
        preset = d.raw_preset;
      } else {
        for (const auto& name : policies::preset_names()) {
          if (name == r.model) preset = name;
        }
        if (preset.empty()) {
          std::string names = "dnn, softmax, raw";
          for (const auto& name : policies::preset_names()) names += ", " + name;
          bad_run(fmt::format("model '{}' is not one of {}", r.model, names));
        }
      }
      const int qubits =
          preset == "cognitive-radio-softmax" && spec.env.channels ? *spec.env.channels : 0;
      spec.model.pqc = policies::preset_model(preset, r.depth, qubits);
      spec.model.preset = preset;
    }
    has_beta = spec.model.pqc.kind == policies::PolicyKind::softmax;
    // Table 2 gives [α_φ, α_w, α_λ]; trainable entangling angles θ share α_φ (our reading).
    for (const auto& g : policies::parameter_groups(policies::layout_of(spec.model.pqc))) {
      if (g.name == "phi" || g.name == "theta") rates[g.name] = d.lr_phi;
      if (g.name == "lambda") rates[g.name] = d.lr_lambda;
      if (g.name == "w") rates[g.name] = d.lr_w;
    }
  }
  for (const auto& [group, rate] : r.learning_rates) rates[group] = rate;
  if (spec.model.dnn && (r.fixed_lambda || r.fixed_weights)) {
    bad_run(fmt::format("fixed {} apply to PQC models, not to the dnn",
                        r.fixed_lambda ? "encoding weights (lambda)" : "observable weights (w)"));
  }
  if (r.fixed_weights && spec.model.pqc.kind == policies::PolicyKind::raw)
    bad_run("fixed observable weights apply to SOFTMAX-PQC; a RAW-PQC has no weights w");
  if (r.fixed_lambda) spec.trainer.fixed_groups.insert("lambda");
  if (r.fixed_weights) spec.trainer.fixed_groups.insert("w");
  for (const auto& group : spec.trainer.fixed_groups) {
    if (r.learning_rates.contains(group))
      bad_run(
          fmt::format("a learning rate for group '{}' has no effect: the group is fixed", group));
  }

  TrainerConfig& config = spec.trainer;
  config.episodes = r.episodes;
  config.batch_size = r.batch_size.value_or(d.batch_size);
  config.gamma = r.gamma.value_or(d.gamma);
  config.final_beta = has_beta ? r.final_beta.value_or(d.final_beta) : 1.0;
  config.baseline = r.baseline.value_or(d.baseline);
  config.standardize_returns = r.standardize_returns;
  config.default_learning_rate = 0.01;
  config.learning_rates = rates;
  config.adam.amsgrad = r.amsgrad;
  const std::vector<double>& scale =
      r.observation_scale ? *r.observation_scale : d.observation_scale;
  config.observation_scale =
      Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(scale.size()));
  if (r.shots && *r.shots < 1)
    bad_run(fmt::format("shots {} must be at least 1 (leave it unset for exact expectations)",
                        *r.shots));
  const bool noisy = r.noise && !r.noise->noiseless();
  if (r.gradient == GradientMethod::adjoint && (r.shots || noisy)) {
    bad_run(
        fmt::format("gradient 'adjoint' (exact) cannot be combined with {}; use "
                    "'parameter-shift' or leave the gradient unset",
                    r.shots ? fmt::format("shots = {}", *r.shots)
                            : fmt::format("noise '{}'", r.noise->to_string())));
  }
  if (r.trajectories && !noisy)
    bad_run(fmt::format("trajectories {} apply only under noise", *r.trajectories));
  if (spec.model.dnn && (r.shots || noisy || r.gradient == GradientMethod::parameter_shift))
    bad_run("shots, noise and the parameter-shift gradient apply to PQC models, not to the dnn");
  config.gradient = r.gradient.value_or(r.shots || noisy ? GradientMethod::parameter_shift
                                                         : GradientMethod::adjoint);
  config.estimation.shots = r.shots.value_or(0);
  if (r.noise) config.estimation.noise = *r.noise;
  config.estimation.trajectories = r.trajectories.value_or(1);
  if (spec.model.dnn && r.simulation != policies::CircuitSimulation::op_by_op) {
    bad_run(fmt::format("simulator '{}' applies to PQC models, not to the dnn",
                        policies::circuit_simulation_name(r.simulation)));
  }
  config.simulation = r.simulation;
  // Child seeds of the run's seed: 0 initialises the policy, 1 drives the trainer.
  spec.seed = r.seed;
  spec.init_seed = derive_seed(r.seed, 0);
  config.seed = derive_seed(r.seed, 1);
  validate(config);
  if (r.checkpoint_every_batches < 1)
    bad_run(
        fmt::format("checkpoint every {} batches: must be at least 1", r.checkpoint_every_batches));
  spec.checkpoint_every_batches = r.checkpoint_every_batches;
  check_fixed_groups(spec);
  return spec;
}

void check_fixed_groups(const RunSpec& spec, std::string_view context) {
  const auto& fixed = spec.trainer.fixed_groups;
  if (fixed.empty()) return;
  const std::string where(context);
  std::vector<ParameterGroup> groups;
  if (spec.model.dnn) {
    groups.push_back({"weights", 0, 0});
  } else {
    groups = policies::parameter_groups(policies::layout_of(spec.model.pqc));
  }
  std::string names;
  for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
  for (const auto& name : fixed) {
    if (std::none_of(groups.begin(), groups.end(), [&](const auto& g) { return g.name == name; }))
      throw std::invalid_argument(
          fmt::format("{}: fixed group '{}' is not a parameter group of the model (groups: {})",
                      where, name, names));
  }
  const policies::PqcModel& m = spec.model.pqc;
  if (spec.model.dnn || !fixed.contains("w") || m.kind != policies::PolicyKind::softmax ||
      m.observables.size() < 2)
    return;
  // With w at its initial 1, O_a = Σ coefficient · Z_mask; if every action's sum is the
  // same, π is uniform for every parameter value and nothing can be learnt.
  auto observable = [](const std::vector<policies::WeightedZTerm>& terms) {
    std::map<std::vector<int>, double> sum;
    for (auto t : terms) {
      std::sort(t.qubits.begin(), t.qubits.end());
      sum[t.qubits] += t.coefficient;
    }
    std::erase_if(sum, [](const auto& item) { return item.second == 0.0; });
    return sum;
  };
  const auto first = observable(m.observables.front());
  if (std::all_of(m.observables.begin() + 1, m.observables.end(),
                  [&](const auto& terms) { return observable(terms) == first; })) {
    throw std::invalid_argument(fmt::format(
        "{}: with the observable weights w fixed at 1, every action of this model measures the "
        "same observable, so the policy stays uniform{}",
        where,
        spec.model.preset == "acrobot-softmax"
            ? " (the paper's fixed-weight Acrobot agent measures [Z0, Z0Z1, Z1]: model "
              "softmax, preset acrobot-softmax-fixed-w)"
            : ""));
  }
}

std::string run_settings_hash(const RunSpec& spec) {
  // The top 32 bits: FNV-1a mixes every byte into them.
  return fmt::format("{:08x}", fnv1a(to_json(spec).dump()) >> 32);
}

nlohmann::json to_json(const RunSpec& spec) {
  // Key by key as run.json has always been written (nlohmann sorts object keys).
  nlohmann::json env = {{"id", spec.env.id}};
  if (spec.env.reward) env["reward"] = *spec.env.reward;
  if (spec.env.max_steps) env["max_steps"] = *spec.env.max_steps;
  if (spec.env.pqc_seed) env["pqc_seed"] = *spec.env.pqc_seed;
  if (spec.env.margin) env["margin"] = *spec.env.margin;
  if (spec.env.channels) env["channels"] = *spec.env.channels;
  nlohmann::json model;
  if (spec.model.dnn) {
    model = {{"type", "dnn"}, {"hidden", spec.model.hidden}, {"activation", spec.model.activation}};
  } else {
    model = {{"type", "pqc"},
             {"preset",
              spec.model.preset ? nlohmann::json(*spec.model.preset) : nlohmann::json(nullptr)},
             {"model", policies::to_json(spec.model.pqc)}};
  }
  TrainerConfig trainer = spec.trainer;
  trainer.threads = 1;  // not part of a run's identity
  return {{"format", run_format},
          {"env", env},
          {"model", model},
          {"trainer", to_json(trainer)},
          {"seeds", {{"seed", spec.seed}, {"init", spec.init_seed}, {"trainer", trainer.seed}}},
          {"checkpoint_every_batches", spec.checkpoint_every_batches}};
}

RunSpec run_spec_from_json(const nlohmann::json& j, std::string_view context) {
  // Every field through JsonFields: type, integrality and range checked, unknown
  // fields refused, so a hand-edited run.json is read as written or not at all.
  const std::string where(context);
  if (!j.is_object()) {
    throw std::invalid_argument(fmt::format("{}: the run description is not a JSON object, but {}",
                                            where, pqrl::detail::json_excerpt(j)));
  }
  JsonFields top(j, where);
  const auto format = top.required<std::string>("format");
  if (format != run_format)
    top.fail("format", fmt::format("must be \"{}\", not \"{}\"", run_format, format));
  RunSpec spec;
  JsonFields e(top.required_child("env"), where, "env");
  spec.env.id = e.required<std::string>("id");
  if (e.has("reward")) spec.env.reward = e.required<std::string>("reward");
  if (e.has("max_steps")) spec.env.max_steps = e.required<int>("max_steps");
  if (e.has("pqc_seed")) spec.env.pqc_seed = e.required<std::uint64_t>("pqc_seed");
  if (e.has("margin")) spec.env.margin = e.required<double>("margin");
  if (e.has("channels")) spec.env.channels = e.required<int>("channels");
  e.finish();
  JsonFields m(top.required_child("model"), where, "model");
  const auto type = m.required<std::string>("type");
  if (type == "dnn") {
    spec.model.dnn = true;
    spec.model.hidden = m.required<std::vector<int>>("hidden");
    spec.model.activation = m.required<std::string>("activation");
    with_json_context(where, [&] { return policies::parse_activation(spec.model.activation); });
  } else if (type == "pqc") {
    if (const nlohmann::json* preset = m.child("preset"); preset && !preset->is_null())
      spec.model.preset = m.required<std::string>("preset");
    spec.model.pqc = policies::model_from_json(m.required_child("model"), where + ", model.model");
  } else {
    m.fail("type", fmt::format("= \"{}\" is neither pqc nor dnn", type));
  }
  m.finish();
  spec.trainer = trainer_config_from_json(top.required_child("trainer"), where + ", trainer");
  JsonFields seeds(top.required_child("seeds"), where, "seeds");
  spec.seed = seeds.required<std::uint64_t>("seed");
  spec.init_seed = seeds.required<std::uint64_t>("init");
  // The trainer's seed is stored twice (seeds.trainer and trainer.seed); they must agree.
  if (seeds.required<std::uint64_t>("trainer") != spec.trainer.seed) {
    seeds.fail("trainer", fmt::format("= {} differs from trainer.seed = {}",
                                      pqrl::detail::json_excerpt(j.at("seeds").at("trainer")),
                                      spec.trainer.seed));
  }
  seeds.finish();
  spec.checkpoint_every_batches =
      top.required<int>("checkpoint_every_batches", 1, std::numeric_limits<int>::max());
  top.finish();
  check_fixed_groups(spec, where);
  return spec;
}

std::unique_ptr<envs::Env> make_env(const RunSpec& spec) {
  envs::EnvOptions options;
  if (spec.env.reward)
    options.mountain_car_reward = envs::parse_mountain_car_reward(*spec.env.reward);
  options.max_steps = spec.env.max_steps;
  if (spec.env.pqc_seed) options.pqc_seed = *spec.env.pqc_seed;
  if (spec.env.margin) options.margin = *spec.env.margin;
  if (spec.env.channels) options.num_channels = *spec.env.channels;
  return envs::make(spec.env.id, options);
}

std::unique_ptr<Policy> make_policy(const RunSpec& spec, const envs::Env& env) {
  Rng rng(spec.init_seed);
  if (spec.model.dnn) {
    policies::DnnConfig config;
    config.input_dim = env.observation_space().dim();
    config.hidden = spec.model.hidden;
    config.num_actions = env.num_actions();
    config.activation = policies::parse_activation(spec.model.activation);
    return std::make_unique<policies::DnnPolicy>(config, rng);
  }
  return policies::make_pqc_policy(spec.model.pqc, rng);
}

nlohmann::json parameters_json(const RunSpec& spec, const Policy& policy) {
  if (spec.model.dnn) return {{"weights", to_json_array(policy.parameters())}};
  return policies::parameters_to_json(spec.model.pqc, policy.parameters());
}

}  // namespace pqrl::learners::rl
