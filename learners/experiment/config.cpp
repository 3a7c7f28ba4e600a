#include "pqrl/learners/experiment/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "pqrl/core/json_read.hpp"

namespace pqrl::learners::experiment {

const std::vector<std::string>& known_agents() {
  static const std::vector<std::string> names = {"quantum", "dlp-solver",        "random",
                                                 "tabular", "nearest-neighbour", "linear",
                                                 "dnn",     "quantum-kernel"};
  return names;
}

int quantum_votes(const QuantumSettings& settings, std::string* source) {
  if (settings.votes != 0) {
    if (source != nullptr) *source = "config";
    return settings.votes;
  }
  const int m = agents::boosting_votes(1.0 - settings.delta, settings.boost_delta);
  if (source != nullptr) {
    *source = fmt::format(
        "formula: smallest odd M with P[Binomial(M, 1 - delta = {:.4g}) <= (M-1)/2] <= delta' = "
        "{:.4g}",
        1.0 - settings.delta, settings.boost_delta);
  }
  return m;
}

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("config: " + what); }

}  // namespace

void validate(const ExperimentConfig& c) {
  if (c.bits.empty()) bad("bits is empty");
  for (long b : c.bits) {
    if (b < 8 || b > 4096) bad(fmt::format("bits {} outside [8, 4096]", b));
  }
  if (c.envs.empty()) bad("envs is empty");
  if (c.agents.empty()) bad("agents is empty");
  // A cell listed twice would be counted twice: its seeds would enter the tables twice
  // and halve the confidence intervals as if they were independent.
  for (std::size_t i = 0; i < c.bits.size(); ++i) {
    if (std::find(c.bits.begin(), c.bits.begin() + static_cast<std::ptrdiff_t>(i), c.bits[i]) !=
        c.bits.begin() + static_cast<std::ptrdiff_t>(i))
      bad(fmt::format("bits {} is listed twice", c.bits[i]));
  }
  for (std::size_t i = 0; i < c.envs.size(); ++i) {
    if (std::find(c.envs.begin(), c.envs.begin() + static_cast<std::ptrdiff_t>(i), c.envs[i]) !=
        c.envs.begin() + static_cast<std::ptrdiff_t>(i)) {
      bad(fmt::format("envs lists {} twice (an id and its short name are the same environment)",
                      envs::dlp_kind_id(c.envs[i])));
    }
  }
  for (std::size_t i = 0; i < c.agents.size(); ++i) {
    if (std::find(c.agents.begin(), c.agents.begin() + static_cast<std::ptrdiff_t>(i),
                  c.agents[i]) != c.agents.begin() + static_cast<std::ptrdiff_t>(i))
      bad(fmt::format("agents lists '{}' twice", c.agents[i]));
  }
  for (const auto& a : c.agents) {
    if (std::find(known_agents().begin(), known_agents().end(), a) == known_agents().end()) {
      bad(
          fmt::format("unknown agent '{}' (known: quantum, dlp-solver, random, tabular, "
                      "nearest-neighbour, linear, dnn, quantum-kernel)",
                      a));
    }
  }
  if (c.seeds < 1) bad(fmt::format("seeds {} < 1", c.seeds));
  for (const auto& [env, family] : c.primes) {
    agents::parse_env_kind(env);
    if (family != "safe" && family != "smooth")
      bad(fmt::format("primes.{} = '{}' is neither safe nor smooth", env, family));
  }
  auto unit = [](double x, const char* name) {
    if (!(x >= 0.0 && x <= 1.0)) bad(fmt::format("{} {} outside [0, 1]", name, x));
  };
  unit(c.sl.gamma, "sl.gamma");
  unit(c.cliffwalk.gamma, "cliffwalk.gamma");
  unit(c.cliffwalk.delta, "cliffwalk.delta");
  if (c.cliffwalk.gamma >= 1.0)
    bad(fmt::format("cliffwalk.gamma {} must be < 1", c.cliffwalk.gamma));
  if (c.sl.horizon < 1) bad(fmt::format("sl.horizon {} < 1", c.sl.horizon));
  if (c.sl.eval_episodes < 1 || c.cliffwalk.eval_episodes < 1) bad("eval_episodes must be >= 1");
  if (c.cliffwalk.horizon < 1) bad("cliffwalk.horizon must be >= 1");
  if (c.cliffwalk.max_bits < 8 || c.cliffwalk.max_bits > 4096)
    bad(fmt::format("cliffwalk.max_bits {} outside [8, 4096]", c.cliffwalk.max_bits));
  if (c.deterministic.instances < 1) bad("deterministic.instances must be >= 1");
  if (c.deterministic.instances > max_instances) {
    bad(fmt::format("deterministic.instances {} above the limit {}", c.deterministic.instances,
                    max_instances));
  }
  for (const auto& [name, episodes] :
       {std::pair{"sl", c.sl.eval_episodes}, std::pair{"cliffwalk", c.cliffwalk.eval_episodes}}) {
    if (episodes > max_eval_episodes) {
      bad(fmt::format("{}.eval_episodes {} above the limit {}", name, episodes, max_eval_episodes));
    }
  }
  if (c.quantum.parameters != "proposed" && c.quantum.parameters != "manual") {
    bad(fmt::format("quantum.parameters '{}' is neither proposed nor manual",
                    c.quantum.parameters));
  }
  if (!(c.quantum.epsilon > 0.0 && c.quantum.epsilon < 0.5))
    bad(fmt::format("quantum.epsilon {} outside (0, 1/2)", c.quantum.epsilon));
  if (!(c.quantum.delta > 0.0 && c.quantum.delta < 1.0))
    bad(fmt::format("quantum.delta {} outside (0, 1)", c.quantum.delta));
  if (c.quantum.train_size < 1) bad("quantum.train_size must be >= 1");
  if (c.quantum.votes != 0 && (c.quantum.votes < 1 || c.quantum.votes % 2 == 0))
    bad(fmt::format("quantum.votes {} must be odd and >= 1 (or 0: from the formula)",
                    c.quantum.votes));
  if (!(c.quantum.boost_delta > 0.0 && c.quantum.boost_delta < 1.0))
    bad(fmt::format("quantum.boost_delta {} outside (0, 1)", c.quantum.boost_delta));
  if (c.quantum.votes == 0 && !(c.quantum.delta < 0.5))
    bad(fmt::format("quantum.delta {} must be < 1/2 for the vote formula (or set quantum.votes)",
                    c.quantum.delta));
  if (c.quantum.noise != "none" && c.quantum.noise != "shots" && c.quantum.noise != "bounded") {
    bad(fmt::format("quantum.noise '{}' is not none, shots or bounded", c.quantum.noise));
  }
  if (c.quantum.noise != "none" && c.quantum.shots < 1) bad("quantum.shots must be >= 1");
  if (c.dlp_solver.train_size < 1) bad("dlp_solver.train_size must be >= 1");
  if (!(c.dlp_solver.budget_c > 0.0 && c.dlp_solver.budget_c < 1e30))
    bad(fmt::format("dlp_solver.budget_c {} outside (0, 1e30)", c.dlp_solver.budget_c));
  if (!(c.dlp_solver.budget_k >= 0.0 && c.dlp_solver.budget_k <= 64.0))
    bad(fmt::format("dlp_solver.budget_k {} outside [0, 64]", c.dlp_solver.budget_k));
  for (int h : c.dnn.hidden) {
    if (h < 1) bad(fmt::format("dnn.hidden width {} < 1", h));
  }
  if (!(c.dnn.learning_rate > 0.0))
    bad(fmt::format("dnn.learning_rate {} must be > 0", c.dnn.learning_rate));
  if (c.dnn.batch_size < 1) bad(fmt::format("dnn.batch_size {} < 1", c.dnn.batch_size));
}

nlohmann::json to_json(const ExperimentConfig& c) {
  nlohmann::json envs = nlohmann::json::array();
  for (auto kind : c.envs) envs.push_back(std::string(agents::env_kind_name(kind)));
  return {
      {"master_seed", c.master_seed},
      {"bits", c.bits},
      {"envs", envs},
      {"agents", c.agents},
      {"seeds", c.seeds},
      {"primes", c.primes},
      {"sl",
       {{"gamma", c.sl.gamma},
        {"horizon", c.sl.horizon},
        {"train_steps", c.sl.train_steps},
        {"eval_episodes", c.sl.eval_episodes}}},
      {"cliffwalk",
       {{"gamma", c.cliffwalk.gamma},
        {"delta", c.cliffwalk.delta},
        {"horizon", c.cliffwalk.horizon},
        {"train_steps", c.cliffwalk.train_steps},
        {"eval_episodes", c.cliffwalk.eval_episodes},
        {"exact_max_p", c.cliffwalk.exact_max_p},
        {"max_bits", c.cliffwalk.max_bits}}},
      {"deterministic",
       {{"chain", c.deterministic.chain}, {"instances", c.deterministic.instances}}},
      {"quantum",
       {{"parameters", c.quantum.parameters},
        {"epsilon", c.quantum.epsilon},
        {"delta", c.quantum.delta},
        {"train_size", c.quantum.train_size},
        {"t", c.quantum.t},
        {"noise", c.quantum.noise},
        {"shots", c.quantum.shots},
        {"votes", c.quantum.votes},
        {"boost_delta", c.quantum.boost_delta},
        {"max_train_size", c.quantum.max_train_size}}},
      {"dlp_solver",
       {{"budget_c", c.dlp_solver.budget_c},
        {"budget_k", c.dlp_solver.budget_k},
        {"train_size", c.dlp_solver.train_size}}},
      {"dnn",
       {{"hidden", c.dnn.hidden},
        {"learning_rate", c.dnn.learning_rate},
        {"batch_size", c.dnn.batch_size}}},
  };
}

ExperimentConfig config_from_json(const nlohmann::json& json, std::string_view context) {
  const std::string where(context);
  ExperimentConfig c;
  JsonFields top(json, where);
  top.read("master_seed", c.master_seed);
  top.read("bits", c.bits);
  std::vector<std::string> env_names;
  if (top.read("envs", env_names)) {
    c.envs.clear();
    for (const auto& name : env_names)
      c.envs.push_back(with_json_context(where, [&] { return agents::parse_env_kind(name); }));
  }
  top.read("agents", c.agents);
  top.read("seeds", c.seeds);
  // Each section: a JsonFields over the object, every field read, then unknown ones refused.
  const auto section = [&](const char* name, const auto& body) {
    if (const auto* j = top.child(name)) {
      JsonFields f(*j, where, name);
      body(f);
      f.finish();
    }
  };
  section("primes", [&](JsonFields& f) {
    for (const char* env : {"sl", "cliffwalk", "deterministic"}) f.read(env, c.primes[env]);
  });
  section("sl", [&](JsonFields& f) {
    f.read("gamma", c.sl.gamma);
    f.read("horizon", c.sl.horizon);
    f.read("train_steps", c.sl.train_steps);
    f.read("eval_episodes", c.sl.eval_episodes);
  });
  section("cliffwalk", [&](JsonFields& f) {
    f.read("gamma", c.cliffwalk.gamma);
    f.read("delta", c.cliffwalk.delta);
    f.read("horizon", c.cliffwalk.horizon);
    f.read("train_steps", c.cliffwalk.train_steps);
    f.read("eval_episodes", c.cliffwalk.eval_episodes);
    f.read("exact_max_p", c.cliffwalk.exact_max_p);
    f.read("max_bits", c.cliffwalk.max_bits);
  });
  section("deterministic", [&](JsonFields& f) {
    f.read("chain", c.deterministic.chain);
    f.read("instances", c.deterministic.instances);
  });
  section("quantum", [&](JsonFields& f) {
    f.read("parameters", c.quantum.parameters);
    f.read("epsilon", c.quantum.epsilon);
    f.read("delta", c.quantum.delta);
    f.read("train_size", c.quantum.train_size);
    f.read("t", c.quantum.t);
    f.read("noise", c.quantum.noise);
    f.read("shots", c.quantum.shots);
    f.read("votes", c.quantum.votes);
    f.read("boost_delta", c.quantum.boost_delta);
    f.read("max_train_size", c.quantum.max_train_size);
  });
  section("dlp_solver", [&](JsonFields& f) {
    f.read("budget_c", c.dlp_solver.budget_c);
    f.read("budget_k", c.dlp_solver.budget_k);
    f.read("train_size", c.dlp_solver.train_size);
  });
  section("dnn", [&](JsonFields& f) {
    f.read("hidden", c.dnn.hidden);
    f.read("learning_rate", c.dnn.learning_rate);
    f.read("batch_size", c.dnn.batch_size);
  });
  top.finish();
  with_json_context(where, [&] {
    validate(c);
    return 0;
  });
  return c;
}

ExperimentConfig read_config_file(const std::filesystem::path& path) {
  return config_from_json(parse_json_file(path, "config"), json_file_source(path, "config"));
}

ExperimentConfig default_config() { return ExperimentConfig{}; }

std::string settings_hash(const ExperimentConfig& config) {
  nlohmann::json j = to_json(config);
  for (const char* grid : {"bits", "envs", "agents", "seeds"}) j.erase(grid);
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

}  // namespace pqrl::learners::experiment
