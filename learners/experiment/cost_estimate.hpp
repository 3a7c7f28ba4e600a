#pragma once
/// \file
/// Estimated cost of the cells of a separation grid from measured cells (`pqrl separation
/// --dry-run`): a cell's cost is the mean measured total_seconds of the cells of the same
/// bits × env × agent; where none was measured, a power law in the bits fitted to the
/// measured bit sizes of the same env × agent (one measured size: its cost); where the
/// env × agent was never measured, no estimate. Costs are wall seconds of one thread, as
/// the measuring run recorded them.

#include <optional>
#include <string>
#include <vector>

#include "pqrl/learners/experiment/cell_result.hpp"
#include "pqrl/learners/experiment/config.hpp"

namespace pqrl::learners::experiment {

/// The estimate of one cell.
struct CellEstimate {
  CellKey key;
  /// Estimated seconds, or nullopt when nothing like it was measured.
  std::optional<double> seconds;
  /// "measured" (same bits, env, agent), "fitted" (other bits of the env × agent) or
  /// "unknown".
  std::string basis;
};

/// One estimate per cell of `cells`, in their order, from the `measured` cells.
std::vector<CellEstimate> estimate_costs(const std::vector<CellKey>& cells,
                                         const std::vector<CellResult>& measured);

}  // namespace pqrl::learners::experiment
