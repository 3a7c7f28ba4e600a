#include "pqrl/learners/experiment/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace pqrl::learners::experiment {

const std::vector<std::string>& known_agents() {
  static const std::vector<std::string> names = {
      "quantum", "dlp-solver", "random", "tabular", "nearest-neighbour", "linear", "dnn"};
  return names;
}

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("config: " + what); }

// Reads the fields of one JSON object, refusing any field it was not asked for.
class Fields {
 public:
  Fields(const nlohmann::json& json, std::string path) : json_(json), path_(std::move(path)) {
    if (!json_.is_object()) bad(fmt::format("'{}' must be an object", path_));
  }
  ~Fields() noexcept(false) {
    if (std::uncaught_exceptions() > 0) return;
    for (const auto& item : json_.items()) {
      if (!used_.count(item.key())) bad(fmt::format("unknown field '{}{}'", prefix(), item.key()));
    }
  }
  template <class T>
  void read(const char* key, T& value) {
    used_.insert(key);
    if (!json_.contains(key)) return;
    try {
      value = json_.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
      bad(fmt::format("field '{}{}' has the wrong type ({})", prefix(), key, json_.at(key).dump()));
    }
  }
  const nlohmann::json* child(const char* key) {
    used_.insert(key);
    return json_.contains(key) ? &json_.at(key) : nullptr;
  }
  std::string prefix() const { return path_.empty() ? "" : path_ + "."; }

 private:
  const nlohmann::json& json_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace

void validate(const ExperimentConfig& c) {
  if (c.bits.empty()) bad("bits is empty");
  for (long b : c.bits) {
    if (b < 8 || b > 4096) bad(fmt::format("bits {} outside [8, 4096]", b));
  }
  if (c.envs.empty()) bad("envs is empty");
  if (c.agents.empty()) bad("agents is empty");
  for (const auto& a : c.agents) {
    if (std::find(known_agents().begin(), known_agents().end(), a) == known_agents().end()) {
      bad(
          fmt::format("unknown agent '{}' (known: quantum, dlp-solver, random, tabular, "
                      "nearest-neighbour, linear, dnn)",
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
  if (c.deterministic.instances < 1) bad("deterministic.instances must be >= 1");
  if (c.quantum.parameters != "proposed" && c.quantum.parameters != "manual") {
    bad(fmt::format("quantum.parameters '{}' is neither proposed nor manual",
                    c.quantum.parameters));
  }
  if (!(c.quantum.epsilon > 0.0 && c.quantum.epsilon < 0.5))
    bad(fmt::format("quantum.epsilon {} outside (0, 1/2)", c.quantum.epsilon));
  if (!(c.quantum.delta > 0.0 && c.quantum.delta < 1.0))
    bad(fmt::format("quantum.delta {} outside (0, 1)", c.quantum.delta));
  if (c.quantum.train_size < 1) bad("quantum.train_size must be >= 1");
  if (c.quantum.votes < 1 || c.quantum.votes % 2 == 0)
    bad(fmt::format("quantum.votes {} must be odd and >= 1", c.quantum.votes));
  if (c.quantum.noise != "none" && c.quantum.noise != "shots" && c.quantum.noise != "bounded") {
    bad(fmt::format("quantum.noise '{}' is not none, shots or bounded", c.quantum.noise));
  }
  if (c.quantum.noise != "none" && c.quantum.shots < 1) bad("quantum.shots must be >= 1");
  if (c.dlp_solver.train_size < 1) bad("dlp_solver.train_size must be >= 1");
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
        {"exact_max_p", c.cliffwalk.exact_max_p}}},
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
        {"max_train_size", c.quantum.max_train_size}}},
      {"dlp_solver",
       {{"max_group_operations", c.dlp_solver.max_group_operations},
        {"train_size", c.dlp_solver.train_size}}},
      {"dnn",
       {{"hidden", c.dnn.hidden},
        {"learning_rate", c.dnn.learning_rate},
        {"batch_size", c.dnn.batch_size}}},
  };
}

ExperimentConfig config_from_json(const nlohmann::json& json) {
  ExperimentConfig c;
  Fields top(json, "");
  top.read("master_seed", c.master_seed);
  top.read("bits", c.bits);
  std::vector<std::string> env_names;
  top.read("envs", env_names);
  if (json.contains("envs")) {
    c.envs.clear();
    for (const auto& name : env_names) c.envs.push_back(agents::parse_env_kind(name));
  }
  top.read("agents", c.agents);
  top.read("seeds", c.seeds);
  if (const auto* primes = top.child("primes")) {
    Fields f(*primes, "primes");
    for (const char* env : {"sl", "cliffwalk", "deterministic"}) f.read(env, c.primes[env]);
  }
  if (const auto* sl = top.child("sl")) {
    Fields f(*sl, "sl");
    f.read("gamma", c.sl.gamma);
    f.read("horizon", c.sl.horizon);
    f.read("train_steps", c.sl.train_steps);
    f.read("eval_episodes", c.sl.eval_episodes);
  }
  if (const auto* cw = top.child("cliffwalk")) {
    Fields f(*cw, "cliffwalk");
    f.read("gamma", c.cliffwalk.gamma);
    f.read("delta", c.cliffwalk.delta);
    f.read("horizon", c.cliffwalk.horizon);
    f.read("train_steps", c.cliffwalk.train_steps);
    f.read("eval_episodes", c.cliffwalk.eval_episodes);
    f.read("exact_max_p", c.cliffwalk.exact_max_p);
  }
  if (const auto* d = top.child("deterministic")) {
    Fields f(*d, "deterministic");
    f.read("chain", c.deterministic.chain);
    f.read("instances", c.deterministic.instances);
  }
  if (const auto* q = top.child("quantum")) {
    Fields f(*q, "quantum");
    f.read("parameters", c.quantum.parameters);
    f.read("epsilon", c.quantum.epsilon);
    f.read("delta", c.quantum.delta);
    f.read("train_size", c.quantum.train_size);
    f.read("t", c.quantum.t);
    f.read("noise", c.quantum.noise);
    f.read("shots", c.quantum.shots);
    f.read("votes", c.quantum.votes);
    f.read("max_train_size", c.quantum.max_train_size);
  }
  if (const auto* s = top.child("dlp_solver")) {
    Fields f(*s, "dlp_solver");
    f.read("max_group_operations", c.dlp_solver.max_group_operations);
    f.read("train_size", c.dlp_solver.train_size);
  }
  if (const auto* d = top.child("dnn")) {
    Fields f(*d, "dnn");
    f.read("hidden", c.dnn.hidden);
    f.read("learning_rate", c.dnn.learning_rate);
    f.read("batch_size", c.dnn.batch_size);
  }
  validate(c);
  return c;
}

ExperimentConfig default_config() { return ExperimentConfig{}; }

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string settings_hash(const ExperimentConfig& config) {
  nlohmann::json j = to_json(config);
  for (const char* grid : {"bits", "envs", "agents", "seeds"}) j.erase(grid);
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

}  // namespace pqrl::learners::experiment
