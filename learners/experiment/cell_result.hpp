#pragma once
/// \file
/// The result of one cell of the separation experiment as a value: what run_cell
/// computes, what a cell file (OUT/cells/<id>.json) holds and what results.json lists.
/// to_json and cell_result_from_json are the one place where a cell's JSON is written
/// and read; a cell file round-trips through them byte for byte.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/agents/evaluation.hpp"
#include "pqrl/learners/agents/lemma_checks.hpp"

namespace pqrl::learners::experiment {

/// One cell of the grid.
struct CellKey {
  long bits = 8;
  agents::EnvKind env = agents::EnvKind::sl;
  std::string agent;
  int seed_index = 0;
  /// File-name id, e.g. "b032-cliffwalk-quantum-s01".
  std::string id() const;
  friend bool operator==(const CellKey&, const CellKey&) = default;
};

/// The child seeds of one cell (see runner.hpp).
struct CellSeeds {
  std::uint64_t instance = 0;
  std::uint64_t agent = 0;
  std::uint64_t learn = 0;
  std::uint64_t eval = 0;
  friend bool operator==(const CellSeeds&, const CellSeeds&) = default;
};

/// What a cell measured ("result"). Numbers that were not finite are NaN (written as
/// JSON null); optionals are absent where the cell's environment has no such quantity.
struct CellOutcome {
  /// Mean return with its 95% interval.
  agents::MeanCi value;
  /// Accuracy on the test states (SL-DLP, Cliffwalk-DLP when measured, Deterministic-DLP).
  std::optional<agents::MeanCi> accuracy;
  /// Exact value and accuracy where p is small enough to enumerate the states.
  std::optional<double> exact_value;
  std::optional<double> exact_accuracy;
  /// Deterministic-DLP: fraction of instances whose exact value is 1.
  std::optional<agents::MeanCi> fraction_value_one;
  /// The random and the optimal policy's values, and the share of states seen in training.
  double v_rand = 0.0;
  double v_opt = 0.0;
  double coverage = 0.0;
  /// The bounds of the lemmas beside the measurements, and whether any is violated.
  std::vector<agents::BoundCheck> checks;
  bool violated = false;
  /// The return of every evaluation episode (Deterministic-DLP: of every instance), in
  /// order: episode e starts from the same state for every agent of the cell's (bits,
  /// env, seed), so the table's differences between agents are paired.
  std::vector<double> returns;
};

/// Wall-clock seconds of a cell: the only fields that differ between runs.
struct CellTiming {
  double setup_seconds = 0.0;
  double learn_seconds = 0.0;
  double eval_seconds = 0.0;
  double total_seconds = 0.0;
};

/// One cell's result.
struct CellResult {
  CellKey key;
  /// The run's master seed and the cell's child seeds.
  std::uint64_t master_seed = 0;
  CellSeeds seeds;
  /// What the instance (p, g, family, concept, settings) and the agent describe of
  /// themselves; their fields differ between instances and agents.
  nlohmann::json instance = nlohmann::json::object();
  nlohmann::json agent = nlohmann::json::object();
  /// "quantum" or "classical".
  std::string agent_class;
  CellOutcome result;
  /// settings_hash() of the run's config, and the pqrl version that computed the cell.
  std::string settings_hash;
  std::string version;
  CellTiming timing;
};

/// The cell's JSON (its file's content; keys sorted, as nlohmann writes objects).
nlohmann::json to_json(const CellResult& cell);

/// Reads a cell's JSON: exactly the fields to_json writes, with their types (unknown,
/// missing or mistyped fields are refused), an id matching its key. Throws
/// std::invalid_argument "SOURCE: …" naming the field.
CellResult cell_result_from_json(const nlohmann::json& json, const std::string& source);

}  // namespace pqrl::learners::experiment
