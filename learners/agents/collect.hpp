#pragma once
/// \file
/// Gathering labelled states from a DLP environment the way a classical agent can:
/// act, read the reward, infer the label (label_from_reward), or read a label the
/// environment shows (Deterministic-DLP's training states). Nothing here reads a
/// discrete log.

#include <cstdint>
#include <vector>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"
#include "pqrl/learners/agents/agent.hpp"

namespace pqrl::learners::agents {

/// How collect_labelled_states spends its steps.
struct CollectOptions {
  /// Keep each state x once (Lemma 5: distinct samples, so the cliff's temporal
  /// structure does not bias the data set).
  bool distinct = false;
  /// Use only the first step of every episode, then reset: each episode starts in a
  /// uniform state, so the examples are i.i.d. uniform (Lemma 5's collection).
  bool first_step_only = false;
  /// Stop once this many examples are held (0: no limit besides the budget).
  std::size_t max_examples = 0;
};

/// Labelled states gathered in at most `step_budget` steps of uniformly random
/// actions. The first reset uses a seed drawn from `rng`, later ones continue the
/// environment's stream. Examples come in the order they were met.
std::vector<LabelledState> collect_labelled_states(envs::DlpEnv& env, std::uint64_t step_budget,
                                                   Rng& rng, const CollectOptions& options = {});

}  // namespace pqrl::learners::agents
