#pragma once
/// \file
/// The separation experiment over a task farm (core/task_farm.hpp): every MPI rank
/// computes cells, rank 0 alone checks and writes them. The farm's context is the
/// config (as JSON) and the version, so a worker computes exactly the cell rank 0
/// asks for without reading any file; task i is the cell grid(config)[i] and its result
/// is the cell file's content, byte for byte what a single-process run writes.

#include <string>

#include "pqrl/core/task_farm.hpp"
#include "pqrl/learners/experiment/config.hpp"
#include "pqrl/learners/experiment/runner.hpp"

namespace pqrl::learners::experiment {

/// The context of a farmed separation run: {"config": …, "version": …} as JSON text.
std::string cell_farm_context(const ExperimentConfig& config, const std::string& version);

/// What every rank computes from such a context: task i is the cell file content of
/// grid(config)[i] (cell_file_content). Throws std::invalid_argument when the context is
/// not one cell_farm_context wrote, and for an index beyond the grid.
ComputeFactory cell_farm_compute(const InstanceFactory& factory);

/// A RunOptions::execute that runs the cells on `farm` (every rank's threads), handing
/// out the largest bit sizes first (then in grid order); after
/// each run, `*stats` (when not null) holds the farm's measurements. `farm` must outlive
/// the executor.
CellExecutor farm_executor(TaskFarm& farm, const ExperimentConfig& config,
                           const std::string& version, const InstanceFactory& factory,
                           FarmStats* stats);

}  // namespace pqrl::learners::experiment
