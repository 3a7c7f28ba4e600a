#include "pqrl/learners/experiment/runner.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/json_read.hpp"
#include "pqrl/core/parallel.hpp"
#include "pqrl/core/random.hpp"
#include "pqrl/core/run_folder.hpp"
#include "pqrl/envs/dlp/cliffwalk_value.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "pqrl/learners/experiment/tables.hpp"

namespace pqrl::learners::experiment {

namespace agents = learners::agents;
using nlohmann::json;

std::string CellKey::id() const {
  return fmt::format("b{:04d}-{}-{}-s{:02d}", bits, agents::env_kind_name(env), agent, seed_index);
}

std::vector<CellKey> grid(const ExperimentConfig& config) {
  std::vector<CellKey> cells;
  for (long bits : config.bits) {
    for (auto env : config.envs) {
      for (const auto& agent : config.agents) {
        for (int s = 0; s < config.seeds; ++s) cells.push_back({bits, env, agent, s});
      }
    }
  }
  return cells;
}

CellSeeds cell_seeds(const ExperimentConfig& config, const CellKey& key) {
  CellSeeds seeds;
  const std::uint64_t by_bits =
      derive_seed(config.master_seed, static_cast<std::uint64_t>(key.bits));
  const std::uint64_t by_env =
      derive_seed(by_bits, fnv1a(std::string(agents::env_kind_name(key.env))));
  seeds.instance = derive_seed(by_env, static_cast<std::uint64_t>(key.seed_index));
  seeds.agent = derive_seed(seeds.instance, fnv1a(key.agent));
  seeds.learn = derive_seed(seeds.agent, 1);
  seeds.eval = derive_seed(seeds.agent, 2);
  return seeds;
}

agents::AgentClass agent_class(const std::string& name) {
  if (name == "quantum") return agents::AgentClass::quantum;
  if (name == "dlp-solver") return agents::AgentClass::classical_dlp_solver;
  return agents::AgentClass::classical;
}

namespace {

json ci_json(const agents::MeanCi& ci) {
  return {{"mean", ci.mean},
          {"half_width", ci.half_width},
          {"low", ci.low},
          {"high", ci.high},
          {"samples", ci.samples}};
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double as_double(const dlp::BigInt& x) { return NTL::conv<double>(x); }

}  // namespace

json run_cell(const ExperimentConfig& config, const CellKey& key, const InstanceFactory& factory,
              const std::string& version) {
  const auto start = std::chrono::steady_clock::now();
  const CellSeeds seeds = cell_seeds(config, key);
  auto instance = factory(config, key, seeds.instance);
  const double setup_seconds = seconds_since(start);
  const double order = as_double(instance->order());

  agents::CheckInput check;
  check.kind = key.env;
  check.agent_class = agent_class(key.agent);
  check.dlp_hard = instance->dlp_hard();
  check.dlp_easy = instance->dlp_easy();
  json result;
  json agent_info;
  double learn_seconds = 0.0;
  double eval_seconds = 0.0;

  if (key.env != agents::EnvKind::deterministic) {
    const bool sl = key.env == agents::EnvKind::sl;
    std::uint64_t train_steps = sl ? config.sl.train_steps : config.cliffwalk.train_steps;
    if (train_steps == 0) train_steps = instance->default_train_steps();
    auto env = instance->make_env(derive_seed(seeds.instance, 1));
    auto agent = instance->make_agent(key.agent, *env, seeds.agent);
    Rng learn_rng(seeds.learn);
    auto t0 = std::chrono::steady_clock::now();
    agents::BudgetedEnv budgeted(*env, train_steps);
    agent->learn(budgeted, train_steps, learn_rng);
    learn_seconds = seconds_since(t0);
    agent_info = agent->describe();
    agent_info["train_steps"] = train_steps;
    // Agents that train on copies of the environment (the DNN) count those steps themselves.
    agent_info["train_steps_used"] = budgeted.steps() + agent->steps_on_copies();

    t0 = std::chrono::steady_clock::now();
    Rng eval_rng(seeds.eval);
    agents::EvaluationConfig evaluation_config;
    evaluation_config.episodes = sl ? config.sl.eval_episodes : config.cliffwalk.eval_episodes;
    evaluation_config.max_steps =
        sl ? static_cast<std::uint64_t>(config.sl.horizon) : config.cliffwalk.horizon;
    const auto evaluation = agents::evaluate_agent(*agent, *env, evaluation_config, eval_rng);
    check.value = evaluation.value;
    check.accuracy = evaluation.accuracy;
    result["value"] = ci_json(evaluation.value);
    if (evaluation.accuracy) result["accuracy"] = ci_json(*evaluation.accuracy);
    check.coverage = std::min(1.0, static_cast<double>(train_steps) / order);
    if (sl) {
      check.gamma = config.sl.gamma;
      check.sl_horizon = config.sl.horizon;
    } else {
      check.gamma = config.cliffwalk.gamma;
      check.delta = config.cliffwalk.delta;
      if (order + 1.0 < static_cast<double>(config.cliffwalk.exact_max_p)) {
        auto labels = instance->small_labels();
        const auto probe = agent->probability_plus_one({dlp::BigInt(1), 0});
        if (labels && probe) {
          const auto correct =
              agents::correct_probabilities(*agent, dlp::to_u64(instance->order()) + 1, *labels);
          const auto exact = envs::cliffwalk_exact_values(correct, check.gamma, check.delta);
          check.exact_value = exact.initial_value;
          check.exact_accuracy = exact.accuracy;
          result["exact_value"] = exact.initial_value;
          result["exact_accuracy"] = exact.accuracy;
        }
      }
    }
    eval_seconds = seconds_since(t0);
  } else {
    // Lemma 6: each instance (T, x_k) is a new environment of the cell's group and
    // concept; the agent learns from the chain within the episode (budget 0 before).
    std::vector<double> returns, exact;
    bool exact_known = true;
    auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t i = 0; i < config.deterministic.instances; ++i) {
      auto env = instance->make_env(derive_seed(seeds.instance, 100 + i));
      auto agent = instance->make_agent(key.agent, *env, derive_seed(seeds.agent, i));
      Rng rng(derive_seed(seeds.eval, i));
      agents::BudgetedEnv budgeted(*env, 0);
      agent->learn(budgeted, 0, rng);
      // Walk the chain once: k training steps and the test step.
      agents::EvaluationConfig one{1, std::uint64_t{1} << 40};
      const auto evaluation = agents::evaluate_agent(*agent, *env, one, rng);
      returns.push_back(evaluation.returns.front());
      if (evaluation.judged_correct_probability.size() == 1) {
        exact.push_back(evaluation.judged_correct_probability.front());
      } else {
        exact_known = false;
      }
      if (i == 0) agent_info = agent->describe();
    }
    eval_seconds = seconds_since(t0);
    std::uint64_t wins = 0;
    for (double r : returns) wins += r == 1.0 ? 1 : 0;
    check.value = agents::wilson_ci95(wins, returns.size());
    check.accuracy = check.value;
    check.gamma = 1.0;
    result["value"] = ci_json(check.value);
    result["accuracy"] = ci_json(check.value);
    if (exact_known) {
      std::uint64_t ones = 0;
      double sum = 0.0;
      for (double v : exact) {
        ones += v == 1.0 ? 1 : 0;
        sum += v;
      }
      check.fraction_value_one = agents::wilson_ci95(ones, exact.size());
      result["exact_value"] = sum / static_cast<double>(exact.size());
      result["fraction_value_one"] = ci_json(*check.fraction_value_one);
    }
    const double k = static_cast<double>(instance->describe().value("chain", std::uint64_t{0}));
    check.coverage = std::min(1.0, k / order);
  }

  const auto reference = agents::reference_values(key.env, check.gamma, check.sl_horizon);
  result["v_rand"] = reference.v_rand;
  result["v_opt"] = reference.v_opt;
  result["coverage"] = check.coverage;
  json checks = json::array();
  bool violated = false;
  for (const auto& c : agents::lemma_checks(check)) {
    checks.push_back({{"name", c.name},
                      {"statement", c.statement},
                      {"bound", c.bound},
                      {"kind", c.lower ? "lower" : "upper"},
                      {"measured", c.measured},
                      {"violated", c.violated}});
    violated = violated || c.violated;
  }
  result["checks"] = checks;
  result["violated"] = violated;

  return {
      {"key",
       {{"bits", key.bits},
        {"env", std::string(agents::env_kind_name(key.env))},
        {"agent", key.agent},
        {"seed_index", key.seed_index}}},
      {"id", key.id()},
      {"seeds",
       {{"master", config.master_seed},
        {"instance", seeds.instance},
        {"agent", seeds.agent},
        {"learn", seeds.learn},
        {"eval", seeds.eval}}},
      {"instance", instance->describe()},
      {"agent", agent_info},
      {"agent_class", key.agent == "quantum" ? "quantum" : "classical"},
      {"result", result},
      {"settings_hash", settings_hash(config)},
      {"version", version},
      {"timing",
       {{"setup_seconds", setup_seconds},
        {"learn_seconds", learn_seconds},
        {"eval_seconds", eval_seconds},
        {"total_seconds", seconds_since(start)}}},
  };
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto fail = [&] {
    return std::invalid_argument(fmt::format("shard: '{}' is not i/N with 0 <= i < N", text));
  };
  if (slash == std::string::npos) throw fail();
  try {
    std::size_t used_i = 0, used_n = 0;
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    const int i = std::stoi(a, &used_i);
    const int n = std::stoi(b, &used_n);
    if (used_i != a.size() || used_n != b.size() || n < 1 || i < 0 || i >= n) throw fail();
    return {i, n};
  } catch (const std::logic_error&) {
    throw fail();
  }
}

namespace {

std::filesystem::path cell_path(const std::filesystem::path& out, const CellKey& key) {
  return out / "cells" / (key.id() + ".json");
}

// A number, or null where the value was not finite when written (nlohmann writes NaN as null).
void read_number_or_null(JsonFields& f, const char* key) {
  if (const auto* j = f.child(key); j && !j->is_null())
    (void)read_json_value<double>(*j, f.context(), f.path_of(key));
}

// A mean with its confidence interval (ci_json).
void check_ci(JsonFields& parent, const char* key, bool required) {
  const auto* j = required ? &parent.required_child(key) : parent.child(key);
  if (!j) return;
  JsonFields f(*j, parent.context(), parent.path_of(key));
  (void)f.required<double>("mean");
  (void)f.required<double>("half_width");
  read_number_or_null(f, "low");
  read_number_or_null(f, "high");
  (void)f.required<std::uint64_t>("samples");
  f.finish();
}

// Refuses a cell whose fields are not those run_cell writes, with the types the tables
// read, or whose key is not the one its file is named after.
void check_cell(const json& cell, const std::string& source, const std::string& file_id,
                const ExperimentConfig& config) {
  JsonFields top(cell, source);
  JsonFields key(top.required_child("key"), source, "key");
  CellKey k;
  k.bits = key.required<long>("bits", 8, 4096);
  k.env = with_json_context(
      source, [&] { return agents::parse_env_kind(key.required<std::string>("env")); });
  k.agent = key.required<std::string>("agent");
  k.seed_index = key.required<int>("seed_index", 0, std::numeric_limits<int>::max());
  key.finish();
  const auto id = top.required<std::string>("id");
  if (id != k.id() || id != file_id) {
    top.fail("id", fmt::format("'{}' does not match its key ({}) and file name ({})", id, k.id(),
                               file_id));
  }
  // The seeds are a function of the master seed and the key: a cell whose seeds are not
  // this run's was computed for another instance, whatever its file claims.
  JsonFields seeds(top.required_child("seeds"), source, "seeds");
  const CellSeeds expected = cell_seeds(config, k);
  const std::pair<const char*, std::uint64_t> expected_seeds[] = {{"master", config.master_seed},
                                                                  {"instance", expected.instance},
                                                                  {"agent", expected.agent},
                                                                  {"learn", expected.learn},
                                                                  {"eval", expected.eval}};
  for (const auto& [name, value] : expected_seeds) {
    const auto seed = seeds.required<std::uint64_t>(name);
    if (seed != value) {
      seeds.fail(name, fmt::format("{} is not this run's {} seed {}", seed, name, value));
    }
  }
  seeds.finish();
  // What the instance and the agent describe differs between them; only its shape is fixed.
  for (const char* name : {"instance", "agent"}) {
    if (!top.required_child(name).is_object())
      pqrl::detail::json_wrong_type(source, name, "an object", top.required_child(name));
  }
  (void)top.required<std::string>("agent_class");
  JsonFields result(top.required_child("result"), source, "result");
  check_ci(result, "value", true);
  check_ci(result, "accuracy", false);
  check_ci(result, "fraction_value_one", false);
  for (const char* name : {"exact_value", "exact_accuracy"}) read_number_or_null(result, name);
  for (const char* name : {"v_rand", "v_opt", "coverage"}) (void)result.required<double>(name);
  (void)result.required<bool>("violated");
  const json& checks = result.required_child("checks");
  if (!checks.is_array())
    pqrl::detail::json_wrong_type(source, "result.checks", "an array", checks);
  for (std::size_t i = 0; i < checks.size(); ++i) {
    JsonFields c(checks[i], source, fmt::format("result.checks[{}]", i));
    (void)c.required<std::string>("name");
    (void)c.required<std::string>("statement");
    read_number_or_null(c, "bound");
    const auto kind = c.required<std::string>("kind");
    if (kind != "lower" && kind != "upper") c.fail("kind", "must be lower or upper");
    read_number_or_null(c, "measured");
    (void)c.required<bool>("violated");
    c.finish();
  }
  result.finish();
  (void)top.required<std::string>("settings_hash");
  (void)top.required<std::string>("version");
  JsonFields timing(top.required_child("timing"), source, "timing");
  for (const char* name : {"setup_seconds", "learn_seconds", "eval_seconds", "total_seconds"})
    read_number_or_null(timing, name);
  timing.finish();
  top.finish();
}

// What load_cell found in a cell file.
struct LoadedCell {
  /// The cell, when the file holds a finished cell of this run.
  std::optional<json> cell;
  /// Why the file is not used, when it exists but does not belong ("" when missing).
  std::string problem;
};

// A finished cell of this config, or why not: missing, not JSON (torn), beyond the size
// or depth limits, not shaped as run_cell writes it, another config's (settings hash,
// seeds), or another cell's (its key or id against its file name). Such a file is
// never tabulated; the runner computes the cell again and replaces the file.
LoadedCell load_cell(const std::filesystem::path& path, const ExperimentConfig& config,
                     const std::string& hash) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {};
  try {
    // A cell is a few kilobytes; 16 MiB is far beyond any real one.
    json cell = parse_json_file(path, "cell", JsonLimits{std::size_t{16} << 20, 32});
    const std::string source = json_file_source(path, "cell");
    if (!cell.is_object() || !cell.contains("settings_hash") ||
        !cell.at("settings_hash").is_string()) {
      throw std::invalid_argument(source + ": no settings_hash");
    }
    if (const auto theirs = cell.at("settings_hash").get<std::string>(); theirs != hash) {
      throw std::invalid_argument(
          fmt::format("{}: computed with other settings (settings hash {}, this run {})", source,
                      theirs, hash));
    }
    check_cell(cell, source, path.stem().string(), config);
    return {std::move(cell), ""};
  } catch (const std::exception& e) {
    return {std::nullopt, e.what()};
  }
}

// The grid lists of a config, as a user writes them: "bits 8,16", "envs sl", ...
std::string grid_difference(const ExperimentConfig& a, const ExperimentConfig& b) {
  const json ja = to_json(a), jb = to_json(b);
  std::string what;
  for (const char* name : {"bits", "envs", "agents", "seeds"}) {
    if (ja.at(name) == jb.at(name)) continue;
    auto list = [](const json& j) {
      if (!j.is_array()) return j.dump();
      std::string text;
      for (const auto& item : j) {
        if (!text.empty()) text += ",";
        text += item.is_string() ? item.get<std::string>() : item.dump();
      }
      return text;
    };
    if (!what.empty()) what += "; ";
    what += fmt::format("{} {} vs {}", name, list(ja.at(name)), list(jb.at(name)));
  }
  return what;
}

}  // namespace

RunSummary run_experiment(const ExperimentConfig& config, const InstanceFactory& factory,
                          const RunOptions& options) {
  validate(config);
  if (options.jobs < 1)
    throw std::invalid_argument(fmt::format("separation: jobs {} < 1", options.jobs));
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count) {
    throw std::invalid_argument(
        fmt::format("separation: shard {}/{} invalid", options.shard_index, options.shard_count));
  }
  // One run per folder: a second run (same or other settings) is refused while this one
  // writes, so the cells and config.json of a folder always come from one run.
  const pqrl::FolderLock lock(options.out);
  RunSummary summary;
  summary.removed_temporaries = pqrl::remove_stale_temporaries(lock);
  const std::string hash = settings_hash(config);
  const auto config_file = options.out / "config.json";
  if (std::filesystem::exists(config_file)) {
    const json previous = json::parse(pqrl::read_file(config_file));
    if (previous.value("settings_hash", "") != hash) {
      throw std::invalid_argument(
          fmt::format("separation: '{}' holds results of other settings "
                      "(hash {} vs {}); use another --out",
                      options.out.string(), previous.value("settings_hash", ""), hash));
    }
  }
  pqrl::write_file_atomically(
      config_file,
      json{{"config", to_json(config)}, {"settings_hash", hash}, {"version", options.version}}.dump(
          2) +
          "\n");

  const auto all = grid(config);
  std::vector<CellKey> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(options.shard_count)) == options.shard_index)
      mine.push_back(all[i]);
  }
  summary.cells_in_shard = mine.size();

  std::vector<CellKey> todo;
  std::size_t done = 0;
  for (const auto& key : mine) {
    auto loaded = load_cell(cell_path(options.out, key), config, hash);
    if (!loaded.problem.empty()) summary.replaced.push_back(loaded.problem);
    if (loaded.cell) {
      ++summary.reused;
      ++done;
      if (options.progress) options.progress(done, mine.size(), key, 0.0, true);
    } else {
      todo.push_back(key);
    }
  }
  if (options.max_new_cells > 0 && todo.size() > options.max_new_cells)
    todo.resize(options.max_new_cells);

  std::mutex mutex;
  parallel_for(todo.size(), options.jobs, [&](std::size_t i, int) {
    const json cell = run_cell(config, todo[i], factory, options.version);
    pqrl::write_file_atomically(cell_path(options.out, todo[i]), cell.dump(2) + "\n");
    std::lock_guard lock(mutex);
    ++done;
    ++summary.ran;
    if (options.progress) {
      options.progress(done, mine.size(), todo[i], cell["timing"]["total_seconds"].get<double>(),
                       false);
    }
  });

  std::vector<json> cells;
  for (const auto& key : mine) {
    if (auto loaded = load_cell(cell_path(options.out, key), config, hash); loaded.cell)
      cells.push_back(std::move(*loaded.cell));
  }
  summary.complete = cells.size() == mine.size();
  summary.document = results_document(config, std::move(cells));
  write_tables(summary.document, options.out);
  return summary;
}

MergeSummary merge_results(const std::vector<std::filesystem::path>& dirs,
                           const std::filesystem::path& out) {
  if (dirs.empty()) throw std::invalid_argument("separation merge: no directories");
  std::optional<ExperimentConfig> config;
  std::string hash;
  std::map<std::string, json> cells;
  MergeSummary summary;
  for (const auto& dir : dirs) {
    const auto file = dir / "config.json";
    if (!std::filesystem::exists(file)) {
      throw std::invalid_argument(
          fmt::format("separation merge: '{}' has no config.json", dir.string()));
    }
    const json saved = json::parse(pqrl::read_file(file));
    const std::string this_hash = saved.value("settings_hash", "");
    const ExperimentConfig this_config = config_from_json(saved.at("config"));
    if (!config) {
      config = this_config;
      hash = this_hash;
    } else if (this_hash != hash) {
      throw std::invalid_argument(
          fmt::format("separation merge: '{}' was run with other settings (hash "
                      "{} vs {} of '{}')",
                      dir.string(), this_hash, hash, dirs.front().string()));
    } else if (const auto difference = grid_difference(this_config, *config); !difference.empty()) {
      // Shards of one run share its grid; the union of two grids is no run's table.
      throw std::invalid_argument(fmt::format(
          "separation merge: '{}' has another grid than '{}' ({}); merge the shards of one run",
          dir.string(), dirs.front().string(), difference));
    }
    std::map<std::string, bool> in_grid;
    for (const auto& key : grid(*config)) {
      in_grid[key.id()] = true;
      auto loaded = load_cell(cell_path(dir, key), *config, hash);
      if (!loaded.problem.empty()) summary.left_out.push_back(loaded.problem);
      if (loaded.cell) cells.emplace(key.id(), std::move(*loaded.cell));
    }
    // Cell files of no cell of the grid: said, not silently dropped.
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir / "cells", ec), end; !ec && it != end;
         it.increment(ec)) {
      const auto& path = it->path();
      if (path.extension() != ".json" || in_grid.count(path.stem().string()) > 0) continue;
      summary.left_out.push_back(
          fmt::format("cell '{}': not a cell of the grid of this run", path.string()));
    }
  }
  // Merging writes into `out`: no other run may write there at the same time.
  const pqrl::FolderLock lock(out);
  pqrl::remove_stale_temporaries(lock);
  std::vector<json> list;
  for (auto& [id, cell] : cells) list.push_back(std::move(cell));
  json document = results_document(*config, std::move(list));
  if (out != dirs.front() || !std::filesystem::exists(out / "config.json")) {
    pqrl::write_file_atomically(out / "config.json",
                                json{{"config", to_json(*config)},
                                     {"settings_hash", hash},
                                     {"version", document.value("version", "")}}
                                        .dump(2) +
                                    "\n");
  }
  // The merged directory is itself a complete run directory (it can be merged or resumed again).
  for (const auto& cell : document.at("cells")) {
    const auto path = out / "cells" / (cell.at("id").get<std::string>() + ".json");
    if (!load_cell(path, *config, hash).cell)
      pqrl::write_file_atomically(path, cell.dump(2) + "\n");
  }
  write_tables(document, out);
  summary.document = std::move(document);
  return summary;
}

}  // namespace pqrl::learners::experiment
