#include "pqrl/learners/rl/run_extension.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "pqrl/learners/rl/reinforce.hpp"

namespace pqrl::learners::rl {

namespace {

// β of batch k of K, as ReinforceTrainer::beta_for_batch computes it.
double beta_of_batch(double final_beta, long k, long batches) {
  if (batches <= 1) return final_beta;
  return 1.0 + (final_beta - 1.0) * static_cast<double>(k) / static_cast<double>(batches - 1);
}

}  // namespace

ExtendedRun extend_run(const RunSpec& spec, const nlohmann::json& checkpoint, long episodes,
                       bool policy_has_beta) {
  const long before = spec.trainer.episodes;
  const long batch = spec.trainer.batch_size;
  if (episodes < before) {
    throw std::invalid_argument(fmt::format(
        "train: --episodes {} is fewer than the {} episodes of the run; a run is extended, "
        "never shortened",
        episodes, before));
  }
  if (episodes > max_episodes) {
    throw std::invalid_argument(
        fmt::format("train: --episodes {} above the limit {}", episodes, max_episodes));
  }
  ExtendedRun out{spec, checkpoint};
  if (episodes == before) return out;
  long episodes_done = 0, batches_done = 0;
  if (checkpoint.is_object()) {
    episodes_done = checkpoint.value("episodes_done", 0L);
    batches_done = checkpoint.value("batches_done", 0L);
  }
  if (episodes_done == before && before % batch != 0) {
    throw std::invalid_argument(fmt::format(
        "train: the run's last batch had {} episodes, not {} (its {} episodes are not a "
        "multiple of the batch size), so no extension equals a run of {} from the start",
        before % batch, batch, before, episodes));
  }
  if (policy_has_beta) {
    const long old_batches = (before + batch - 1) / batch;
    const long new_batches = (episodes + batch - 1) / batch;
    for (long k = 0; k < batches_done; ++k) {
      if (beta_of_batch(spec.trainer.final_beta, k, old_batches) !=
          beta_of_batch(spec.trainer.final_beta, k, new_batches)) {
        throw std::invalid_argument(fmt::format(
            "train: the run anneals beta to {} over its {} batches, so its batch {} had "
            "another beta than a run of {} episodes would; train that run from the start",
            spec.trainer.final_beta, old_batches, k + 1, episodes));
      }
    }
  }
  out.spec.trainer.episodes = episodes;
  if (out.checkpoint.is_object()) {
    out.checkpoint["config"] = to_json(out.spec.trainer);
    out.checkpoint["run"] = to_json(out.spec);
  }
  return out;
}

}  // namespace pqrl::learners::rl
