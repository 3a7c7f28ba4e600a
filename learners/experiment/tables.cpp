#include "pqrl/learners/experiment/tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/learners/agents/evaluation.hpp"

namespace pqrl::learners::experiment {

using nlohmann::json;

namespace {

std::size_t position(const std::vector<std::string>& list, const std::string& item) {
  return static_cast<std::size_t>(std::find(list.begin(), list.end(), item) - list.begin());
}

std::vector<std::string> env_names(const ExperimentConfig& config) {
  std::vector<std::string> names;
  for (auto kind : config.envs) names.emplace_back(agents::env_kind_name(kind));
  return names;
}

// Sort key of a cell in the config's grid order.
std::tuple<std::size_t, std::size_t, std::size_t, int> grid_order(const ExperimentConfig& config,
                                                                  const json& cell) {
  const auto& key = cell.at("key");
  const long bits = key.at("bits").get<long>();
  return {static_cast<std::size_t>(std::find(config.bits.begin(), config.bits.end(), bits) -
                                   config.bits.begin()),
          position(env_names(config), key.at("env").get<std::string>()),
          position(config.agents, key.at("agent").get<std::string>()),
          key.at("seed_index").get<int>()};
}

std::string number(double x, int digits = 4) { return fmt::format("{:.{}f}", x, digits); }

std::string csv_field(const json& j) {
  if (j.is_null()) return "";
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

}  // namespace

json summarize(const ExperimentConfig& config, const std::vector<json>& cells) {
  // Group cells by (bits, env, agent) in grid order.
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, std::vector<const json*>> groups;
  for (const auto& cell : cells) {
    const auto [b, e, a, s] = grid_order(config, cell);
    groups[{b, e, a}].push_back(&cell);
  }
  json rows = json::array();
  for (const auto& [pos, members] : groups) {
    const json& first = *members.front();
    const double n = static_cast<double>(members.size());
    double sum = 0.0, hw2 = 0.0, acc = 0.0, exact = 0.0, coverage = 0.0;
    bool all_exact = true, all_acc = true, all_fraction = true;
    std::uint64_t ones = 0, instances = 0;
    std::size_t violated_cells = 0;
    std::map<std::string, json> checks;  // name → {statement, bound, kind, violated_cells}
    for (const json* cell : members) {
      const json& r = cell->at("result");
      sum += r.at("value").at("mean").get<double>();
      hw2 += std::pow(r.at("value").at("half_width").get<double>(), 2);
      if (r.contains("accuracy"))
        acc += r.at("accuracy").at("mean").get<double>();
      else
        all_acc = false;
      if (r.contains("exact_value"))
        exact += r.at("exact_value").get<double>();
      else
        all_exact = false;
      if (r.contains("fraction_value_one")) {
        const auto& f = r.at("fraction_value_one");
        instances += f.at("samples").get<std::uint64_t>();
        ones += static_cast<std::uint64_t>(
            std::llround(f.at("mean").get<double>() * f.at("samples").get<double>()));
      } else {
        all_fraction = false;
      }
      coverage += r.at("coverage").get<double>();
      if (r.at("violated").get<bool>()) ++violated_cells;
      for (const auto& c : r.at("checks")) {
        auto& entry = checks[c.at("name").get<std::string>()];
        if (entry.is_null())
          entry = {{"name", c.at("name")},   {"kind", c.at("kind")},
                   {"bound", c.at("bound")}, {"statement", c.at("statement")},
                   {"violated_cells", 0},    {"cells", 0}};
        entry["cells"] = entry["cells"].get<int>() + 1;
        if (c.at("violated").get<bool>())
          entry["violated_cells"] = entry["violated_cells"].get<int>() + 1;
      }
    }
    const double mean = sum / n;
    double spread = 0.0;
    if (members.size() > 1) {
      double squares = 0.0;
      for (const json* cell : members)
        squares += std::pow(cell->at("result").at("value").at("mean").get<double>() - mean, 2);
      spread = 1.96 * std::sqrt(squares / (n - 1.0) / n);
    }
    const double half = std::max(spread, std::sqrt(hw2) / n);
    json row = {
        {"bits", first.at("key").at("bits")},
        {"env", first.at("key").at("env")},
        {"agent", first.at("key").at("agent")},
        {"agent_class", first.at("agent_class")},
        {"seeds", members.size()},
        {"value",
         {{"mean", mean}, {"half_width", half}, {"low", mean - half}, {"high", mean + half}}},
        {"v_rand", first.at("result").at("v_rand")},
        {"v_opt", first.at("result").at("v_opt")},
        {"coverage", coverage / n},
        {"violated_cells", violated_cells},
    };
    if (all_acc) row["accuracy"] = acc / n;
    if (all_exact) row["exact_value"] = exact / n;
    if (all_fraction && instances > 0) {
      row["fraction_value_one"] = static_cast<double>(ones) / static_cast<double>(instances);
      row["instances"] = instances;
    }
    json list = json::array();
    for (auto& [name, c] : checks) list.push_back(c);
    row["checks"] = list;
    rows.push_back(row);
  }
  return rows;
}

json paired_differences(const ExperimentConfig& config, const std::vector<json>& cells) {
  // (bits, env) in grid order → agent → seed index → returns.
  std::map<std::pair<std::size_t, std::size_t>, std::map<std::string, std::map<int, const json*>>>
      points;
  std::map<std::pair<std::size_t, std::size_t>, const json*> first_of;
  for (const auto& cell : cells) {
    const auto [b, e, a, s] = grid_order(config, cell);
    points[{b, e}][cell.at("key").at("agent").get<std::string>()][s] = &cell;
    first_of.emplace(std::pair{b, e}, &cell);
  }
  json rows = json::array();
  for (const auto& [pos, agents_here] : points) {
    const auto quantum = agents_here.find("quantum");
    if (quantum == agents_here.end()) continue;
    std::string best;
    double best_mean = -std::numeric_limits<double>::infinity();
    for (const auto& [agent, by_seed] : agents_here) {
      if (by_seed.begin()->second->at("agent_class") != "classical") continue;
      double sum = 0.0;
      for (const auto& [seed, cell] : by_seed)
        sum += cell->at("result").at("value").at("mean").get<double>();
      const double mean = sum / static_cast<double>(by_seed.size());
      if (mean > best_mean) {
        best_mean = mean;
        best = agent;
      }
    }
    if (best.empty()) continue;
    std::vector<double> differences;
    for (const auto& [seed, q] : quantum->second) {
      const auto c = agents_here.at(best).find(seed);
      if (c == agents_here.at(best).end()) continue;
      const json& rq = q->at("result");
      const json& rc = c->second->at("result");
      if (!rq.contains("returns") || !rc.contains("returns")) continue;
      const auto& a = rq.at("returns");
      const auto& b = rc.at("returns");
      for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        differences.push_back(a[i].get<double>() - b[i].get<double>());
    }
    if (differences.empty()) continue;
    const auto ci = agents::mean_ci95(differences);
    const json& key = first_of.at(pos)->at("key");
    rows.push_back(
        {{"bits", key.at("bits")},
         {"env", key.at("env")},
         {"best_classical", best},
         {"difference",
          {{"mean", ci.mean}, {"half_width", ci.half_width}, {"low", ci.low}, {"high", ci.high}}},
         {"pairs", differences.size()}});
  }
  return rows;
}

json results_document(const ExperimentConfig& config, std::vector<json> cells) {
  std::sort(cells.begin(), cells.end(), [&](const json& a, const json& b) {
    return grid_order(config, a) < grid_order(config, b);
  });
  std::set<std::string> versions;
  for (const auto& cell : cells) versions.insert(cell.value("version", ""));
  std::string version;
  for (const auto& v : versions) {
    if (!version.empty()) version += ',';
    version += v;
  }
  json document = {
      {"config", to_json(config)}, {"settings_hash", settings_hash(config)}, {"version", version}};
  document["summary"] = summarize(config, cells);
  document["paired"] = paired_differences(config, cells);
  document["cells"] = std::move(cells);
  return document;
}

std::string format_table(const json& document) {
  std::ostringstream out;
  const auto& config = document.at("config");
  std::vector<std::string> envs = config.at("envs").get<std::vector<std::string>>();
  for (const auto& env : envs) {
    std::vector<const json*> rows;
    for (const auto& row : document.at("summary")) {
      if (row.at("env") == env) rows.push_back(&row);
    }
    if (rows.empty()) continue;
    const auto& first = *rows.front();
    std::string title;
    if (env == "sl") {
      title = fmt::format("SL-DLP (Lemma 4): gamma {}, H {}", config.at("sl").at("gamma").dump(),
                          config.at("sl").at("horizon").dump());
    } else if (env == "cliffwalk") {
      title = fmt::format("Cliffwalk-DLP (Lemma 5): gamma {}, delta {}",
                          config.at("cliffwalk").at("gamma").dump(),
                          config.at("cliffwalk").at("delta").dump());
    } else {
      title = "Deterministic-DLP (Lemma 6): value = P[test state labelled right]";
    }
    const auto& quantum = config.at("quantum");
    const int configured_votes = quantum.at("votes").get<int>();
    const std::string votes =
        configured_votes != 0
            ? fmt::format("M = {} (config)", configured_votes)
            : fmt::format("M = {} (formula, delta' = {:.4g})",
                          agents::boosting_votes(1.0 - quantum.at("delta").get<double>(),
                                                 quantum.at("boost_delta").get<double>()),
                          quantum.at("boost_delta").get<double>());
    const auto& solver = config.at("dlp_solver");
    out << fmt::format(
        "{}; V_rand = {}, V_opt = {}; primes: {}; quantum votes {}; dlp-solver budget "
        "{:g}*n^{:g}\n",
        title, number(first.at("v_rand").get<double>()), number(first.at("v_opt").get<double>()),
        config.at("primes").at(env).get<std::string>(), votes, solver.at("budget_c").get<double>(),
        solver.at("budget_k").get<double>());
    out << fmt::format("{:>5}  {:<18} {:>5}  {:>18}  {:>7}  {:>8}  {:>6}  {}\n", "bits", "agent",
                       "seeds", "V (95% CI)", "acc", "exact V", "P[V=1]",
                       "bounds (flag: ! = violated)");
    for (const json* row : rows) {
      const auto& v = row->at("value");
      std::string bounds;
      for (const auto& c : row->at("checks")) {
        const std::string name = c.at("name").get<std::string>();
        if (name.rfind("eq1", 0) == 0 && name.find(".exact") == std::string::npos &&
            row->contains("exact_value"))
          continue;
        const int bad = c.at("violated_cells").get<int>();
        const bool ratio = name.rfind("eq1", 0) != 0;
        bounds += fmt::format(
            "{}{} {} {}{}; ", bad > 0 ? "!" : "", name, c.at("kind") == "lower" ? ">=" : "<=",
            ratio ? number(c.at("bound").get<double>(), 3) : std::string("Eq."),
            bad > 0 ? fmt::format(" ({}/{} cells)", bad, c.at("cells").get<int>()) : "");
      }
      if (!bounds.empty()) bounds.resize(bounds.size() - 2);
      out << fmt::format(
          "{:>5}  {:<18} {:>5}  {:>9} ± {:<6}  {:>7}  {:>8}  {:>6}  {}\n",
          row->at("bits").get<long>(), row->at("agent").get<std::string>(),
          row->at("seeds").get<int>(), number(v.at("mean").get<double>()),
          number(v.at("half_width").get<double>()),
          row->contains("accuracy") ? number(row->at("accuracy").get<double>()) : "-",
          row->contains("exact_value") ? number(row->at("exact_value").get<double>()) : "-",
          row->contains("fraction_value_one")
              ? number(row->at("fraction_value_one").get<double>(), 3)
              : "-",
          bounds);
    }
    // Paired (common random numbers): quantum − best classical on the same episodes.
    if (document.contains("paired")) {
      bool header = false;
      for (const auto& row : document.at("paired")) {
        if (row.at("env") != env) continue;
        if (!header) {
          out << "  paired difference quantum - best classical (same instances and evaluation "
                 "states; mean, 95% CI, pairs):\n";
          header = true;
        }
        const auto& d = row.at("difference");
        out << fmt::format("{:>5}  vs {:<18} {:+.4f} [{:+.4f}, {:+.4f}]  {}\n",
                           row.at("bits").get<long>(), row.at("best_classical").get<std::string>(),
                           d.at("mean").get<double>(), d.at("low").get<double>(),
                           d.at("high").get<double>(), row.at("pairs").get<std::uint64_t>());
      }
    }
    out << '\n';
  }
  return out.str();
}

std::string cells_csv(const json& document) {
  std::ostringstream out;
  out << "id,bits,env,agent,seed_index,agent_class,p,prime,seed_master,seed_instance,seed_agent,"
         "seed_learn,seed_eval,"
         "value,value_half_width,value_low,value_high,accuracy,exact_value,fraction_value_one,v_"
         "rand,v_opt,coverage,"
         "violated,violations,version,setup_seconds,learn_seconds,eval_seconds,total_seconds\n";
  for (const auto& cell : document.at("cells")) {
    const auto& r = cell.at("result");
    const auto& k = cell.at("key");
    const auto& s = cell.at("seeds");
    std::string violations;
    for (const auto& c : r.at("checks")) {
      if (!c.at("violated").get<bool>()) continue;
      if (!violations.empty()) violations += ';';
      violations += c.at("name").get<std::string>();
    }
    const auto& inst = cell.at("instance");
    out << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}"
        "\n",
        cell.at("id").get<std::string>(), csv_field(k.at("bits")), csv_field(k.at("env")),
        csv_field(k.at("agent")), csv_field(k.at("seed_index")), csv_field(cell.at("agent_class")),
        csv_field(inst.value("p", json())), csv_field(inst.value("prime", json())),
        csv_field(s.at("master")), csv_field(s.at("instance")), csv_field(s.at("agent")),
        csv_field(s.at("learn")), csv_field(s.at("eval")), csv_field(r.at("value").at("mean")),
        csv_field(r.at("value").at("half_width")), csv_field(r.at("value").at("low")),
        csv_field(r.at("value").at("high")),
        r.contains("accuracy") ? csv_field(r.at("accuracy").at("mean")) : "",
        csv_field(r.value("exact_value", json())),
        r.contains("fraction_value_one") ? csv_field(r.at("fraction_value_one").at("mean")) : "",
        csv_field(r.at("v_rand")), csv_field(r.at("v_opt")), csv_field(r.at("coverage")),
        r.at("violated").get<bool>() ? 1 : 0, violations, csv_field(cell.value("version", json())),
        csv_field(cell.at("timing").at("setup_seconds")),
        csv_field(cell.at("timing").at("learn_seconds")),
        csv_field(cell.at("timing").at("eval_seconds")),
        csv_field(cell.at("timing").at("total_seconds")));
  }
  return out.str();
}

std::string summary_csv(const json& document) {
  std::ostringstream out;
  out << "bits,env,agent,agent_class,seeds,value,value_half_width,value_low,value_high,accuracy,"
         "exact_value,"
         "fraction_value_one,v_rand,v_opt,coverage,quantum_lower_bound,classical_upper_bound,"
         "violated_cells\n";
  for (const auto& row : document.at("summary")) {
    std::string lower_bound, upper_bound;
    for (const auto& c : row.at("checks")) {
      const std::string name = c.at("name").get<std::string>();
      if (name.rfind("lemma", 0) != 0) continue;
      if (c.at("kind") == "lower")
        lower_bound = c.at("bound").dump();
      else
        upper_bound = c.at("bound").dump();
    }
    const auto& v = row.at("value");
    out << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(row.at("bits")),
        csv_field(row.at("env")), csv_field(row.at("agent")), csv_field(row.at("agent_class")),
        csv_field(row.at("seeds")), csv_field(v.at("mean")), csv_field(v.at("half_width")),
        csv_field(v.at("low")), csv_field(v.at("high")), csv_field(row.value("accuracy", json())),
        csv_field(row.value("exact_value", json())),
        csv_field(row.value("fraction_value_one", json())), csv_field(row.at("v_rand")),
        csv_field(row.at("v_opt")), csv_field(row.at("coverage")), lower_bound, upper_bound,
        csv_field(row.at("violated_cells")));
  }
  return out.str();
}

void write_tables(const json& document, const std::filesystem::path& out) {
  pqrl::write_file_atomically(out / "results.json", document.dump(1) + "\n");
  pqrl::write_file_atomically(out / "results.csv", cells_csv(document));
  pqrl::write_file_atomically(out / "summary.csv", summary_csv(document));
  pqrl::write_file_atomically(out / "table.txt", format_table(document));
}

}  // namespace pqrl::learners::experiment
