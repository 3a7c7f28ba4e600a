#include "pqrl/learners/experiment/cell_result.hpp"

#include <fmt/format.h>

#include <limits>

#include "pqrl/core/json_read.hpp"

namespace pqrl::learners::experiment {

using nlohmann::json;

std::string CellKey::id() const {
  return fmt::format("b{:04d}-{}-{}-s{:02d}", bits, agents::env_kind_name(env), agent, seed_index);
}

namespace {

// nlohmann writes a non-finite double as null; reading null back as NaN keeps the
// file's text when it is written again.
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

json ci_json(const agents::MeanCi& ci) {
  return {{"mean", ci.mean},
          {"half_width", ci.half_width},
          {"low", ci.low},
          {"high", ci.high},
          {"samples", ci.samples}};
}

// A number, or NaN where the value was not finite when written (null).
double number_or_null(JsonFields& f, const char* key) {
  const json& j = f.required_child(key);
  return j.is_null() ? not_a_number : read_json_value<double>(j, f.context(), f.path_of(key));
}

std::optional<double> optional_number_or_null(JsonFields& f, const char* key) {
  if (!f.has(key)) return std::nullopt;
  return number_or_null(f, key);
}

// A mean with its confidence interval (ci_json).
std::optional<agents::MeanCi> read_ci(JsonFields& parent, const char* key, bool required) {
  const auto* j = required ? &parent.required_child(key) : parent.child(key);
  if (!j) return std::nullopt;
  JsonFields f(*j, parent.context(), parent.path_of(key));
  agents::MeanCi ci;
  ci.mean = f.required<double>("mean");
  ci.half_width = f.required<double>("half_width");
  ci.low = number_or_null(f, "low");
  ci.high = number_or_null(f, "high");
  ci.samples = f.required<std::uint64_t>("samples");
  f.finish();
  return ci;
}

}  // namespace

json to_json(const CellResult& cell) {
  const CellOutcome& r = cell.result;
  json result;
  result["value"] = ci_json(r.value);
  if (r.accuracy) result["accuracy"] = ci_json(*r.accuracy);
  if (r.exact_value) result["exact_value"] = *r.exact_value;
  if (r.exact_accuracy) result["exact_accuracy"] = *r.exact_accuracy;
  if (r.fraction_value_one) result["fraction_value_one"] = ci_json(*r.fraction_value_one);
  result["v_rand"] = r.v_rand;
  result["v_opt"] = r.v_opt;
  result["coverage"] = r.coverage;
  json checks = json::array();
  for (const auto& c : r.checks) {
    checks.push_back({{"name", c.name},
                      {"statement", c.statement},
                      {"bound", c.bound},
                      {"kind", c.lower ? "lower" : "upper"},
                      {"measured", c.measured},
                      {"violated", c.violated}});
  }
  result["checks"] = checks;
  result["violated"] = r.violated;
  if (!r.returns.empty()) result["returns"] = r.returns;
  return {
      {"key",
       {{"bits", cell.key.bits},
        {"env", std::string(agents::env_kind_name(cell.key.env))},
        {"agent", cell.key.agent},
        {"seed_index", cell.key.seed_index}}},
      {"id", cell.key.id()},
      {"seeds",
       {{"master", cell.master_seed},
        {"instance", cell.seeds.instance},
        {"agent", cell.seeds.agent},
        {"learn", cell.seeds.learn},
        {"eval", cell.seeds.eval}}},
      {"instance", cell.instance},
      {"agent", cell.agent},
      {"agent_class", cell.agent_class},
      {"result", result},
      {"settings_hash", cell.settings_hash},
      {"version", cell.version},
      {"timing",
       {{"setup_seconds", cell.timing.setup_seconds},
        {"learn_seconds", cell.timing.learn_seconds},
        {"eval_seconds", cell.timing.eval_seconds},
        {"total_seconds", cell.timing.total_seconds}}},
  };
}

CellResult cell_result_from_json(const json& cell, const std::string& source) {
  CellResult c;
  JsonFields top(cell, source);
  JsonFields key(top.required_child("key"), source, "key");
  c.key.bits = key.required<long>("bits", 8, 4096);
  c.key.env = with_json_context(
      source, [&] { return agents::parse_env_kind(key.required<std::string>("env")); });
  c.key.agent = key.required<std::string>("agent");
  c.key.seed_index = key.required<int>("seed_index", 0, std::numeric_limits<int>::max());
  key.finish();
  // The id is derived from the key; one that differs was edited or belongs to another cell.
  if (const auto id = top.required<std::string>("id"); id != c.key.id())
    top.fail("id", fmt::format("'{}' does not match its key ({})", id, c.key.id()));

  JsonFields seeds(top.required_child("seeds"), source, "seeds");
  c.master_seed = seeds.required<std::uint64_t>("master");
  c.seeds.instance = seeds.required<std::uint64_t>("instance");
  c.seeds.agent = seeds.required<std::uint64_t>("agent");
  c.seeds.learn = seeds.required<std::uint64_t>("learn");
  c.seeds.eval = seeds.required<std::uint64_t>("eval");
  seeds.finish();
  // What the instance and the agent describe differs between them; only its shape is fixed.
  for (const char* name : {"instance", "agent"}) {
    const json& j = top.required_child(name);
    if (!j.is_object()) pqrl::detail::json_wrong_type(source, name, "an object", j);
    (std::string(name) == "instance" ? c.instance : c.agent) = j;
  }
  c.agent_class = top.required<std::string>("agent_class");

  JsonFields result(top.required_child("result"), source, "result");
  CellOutcome& r = c.result;
  r.value = *read_ci(result, "value", true);
  r.accuracy = read_ci(result, "accuracy", false);
  r.fraction_value_one = read_ci(result, "fraction_value_one", false);
  r.exact_value = optional_number_or_null(result, "exact_value");
  r.exact_accuracy = optional_number_or_null(result, "exact_accuracy");
  r.v_rand = result.required<double>("v_rand");
  r.v_opt = result.required<double>("v_opt");
  r.coverage = result.required<double>("coverage");
  r.violated = result.required<bool>("violated");
  const json& checks = result.required_child("checks");
  if (!checks.is_array())
    pqrl::detail::json_wrong_type(source, "result.checks", "an array", checks);
  for (std::size_t i = 0; i < checks.size(); ++i) {
    JsonFields f(checks[i], source, fmt::format("result.checks[{}]", i));
    agents::BoundCheck check;
    check.name = f.required<std::string>("name");
    check.statement = f.required<std::string>("statement");
    check.bound = number_or_null(f, "bound");
    const auto kind = f.required<std::string>("kind");
    if (kind != "lower" && kind != "upper") f.fail("kind", "must be lower or upper");
    check.lower = kind == "lower";
    check.measured = number_or_null(f, "measured");
    check.violated = f.required<bool>("violated");
    f.finish();
    r.checks.push_back(std::move(check));
  }
  if (const json* returns = result.child("returns")) {
    if (!returns->is_array())
      pqrl::detail::json_wrong_type(source, "result.returns", "an array", *returns);
    r.returns.reserve(returns->size());
    for (std::size_t i = 0; i < returns->size(); ++i) {
      r.returns.push_back(
          read_json_value<double>((*returns)[i], source, fmt::format("result.returns[{}]", i)));
    }
  }
  result.finish();
  c.settings_hash = top.required<std::string>("settings_hash");
  c.version = top.required<std::string>("version");
  JsonFields timing(top.required_child("timing"), source, "timing");
  c.timing.setup_seconds = number_or_null(timing, "setup_seconds");
  c.timing.learn_seconds = number_or_null(timing, "learn_seconds");
  c.timing.eval_seconds = number_or_null(timing, "eval_seconds");
  c.timing.total_seconds = number_or_null(timing, "total_seconds");
  timing.finish();
  top.finish();
  return c;
}

}  // namespace pqrl::learners::experiment
