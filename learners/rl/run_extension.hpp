#pragma once
/// \file
/// Extending a training run to more episodes (`pqrl train --resume DIR --episodes N`) so
/// that the result is that of a run of N episodes from the start: the episode seeds come
/// from the run's master generator batch after batch, so the first batches of both runs
/// are the same, provided nothing of them depended on the total. Two things do, and an
/// extension is refused where they would differ: β annealing (batch k of K uses
/// β_k = 1 + (β_final − 1)·k/(K − 1), so with β_final ≠ 1 the past batches' β depend on
/// K), and a shorter last batch (E not a multiple of the batch size, and all E done).

#include <nlohmann/json.hpp>

#include "pqrl/learners/rl/run_spec.hpp"

namespace pqrl::learners::rl {

/// A run extended by extend_run: its spec and its checkpoint.
struct ExtendedRun {
  /// The run with trainer.episodes = the new total.
  RunSpec spec;
  /// The checkpoint as that run's ("config" and "run" updated; its counters, parameters,
  /// generator, optimizer and curve as they were); null when the run had none yet.
  nlohmann::json checkpoint;
};

/// The run `spec` and its checkpoint (null: none written yet) extended to `episodes`.
/// `policy_has_beta` says whether the run's policy uses β (SOFTMAX-PQC and DNN do,
/// RAW-PQC does not). Throws std::invalid_argument naming the reason when the extension
/// would not equal a run of `episodes` from the start: fewer episodes than the run has,
/// more than max_episodes, annealed β (final β ≠ 1) on a policy with β once past batches
/// would have had another β, or a finished run whose last batch was short.
ExtendedRun extend_run(const RunSpec& spec, const nlohmann::json& checkpoint, long episodes,
                       bool policy_has_beta);

}  // namespace pqrl::learners::rl
