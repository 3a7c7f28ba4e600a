#pragma once
/// \file
/// The separation experiment's tables: the results document (config, settings hash,
/// version, every cell in grid order, and the summary over seeds), and its renderings
/// as results.json, results.csv (one row per cell), summary.csv (one row per
/// bits × env × agent) and the readable table.txt printed on stdout.
///
/// Summary over seeds: the mean of the cells' values; the 95% half-width is the
/// larger of the spread across seeds (1.96·s/√S) and the cells' own Monte-Carlo
/// half-widths combined (√Σ hw²/S), so neither instance-to-instance variation nor
/// evaluation noise is hidden.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pqrl/learners/experiment/config.hpp"

namespace pqrl::learners::experiment {

/// {"config", "settings_hash", "version", "cells" (grid order), "summary"}.
nlohmann::json results_document(const ExperimentConfig& config, std::vector<nlohmann::json> cells);

/// Paired differences, one row per (bits, env) with a quantum agent and a classical
/// one: quantum − best classical (the classical agent with the highest mean value
/// there), over the evaluation episodes both met from the same start states (same
/// seed index and episode; runner.hpp's evaluation_states_seed), pooled over seeds:
/// the mean with its normal 95% interval, the agent's name and the number of pairs.
nlohmann::json paired_differences(const ExperimentConfig& config,
                                  const std::vector<nlohmann::json>& cells);

/// One row per (bits, env, agent) with cells, in grid order.
nlohmann::json summarize(const ExperimentConfig& config, const std::vector<nlohmann::json>& cells);

/// The readable table: one block per environment, one line per (bits, agent).
std::string format_table(const nlohmann::json& document);
/// CSV of every cell (header line first).
std::string cells_csv(const nlohmann::json& document);
/// CSV of the summary rows (header line first).
std::string summary_csv(const nlohmann::json& document);

/// Writes results.json, results.csv, summary.csv and table.txt into `out`, atomically.
void write_tables(const nlohmann::json& document, const std::filesystem::path& out);

}  // namespace pqrl::learners::experiment
