// Restoring a checkpoint of a small CartPole DNN run (20 episodes in batches of 5): refuses
// with std::invalid_argument, or restores all of it, so the restored trainer's own
// checkpoint restores into a fresh trainer to the same state.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "pqrl/core/json_read.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace rl = pqrl::learners::rl;
namespace policies = pqrl::learners::policies;

namespace {
rl::TrainerConfig config() {
  rl::TrainerConfig c;
  c.episodes = 20;
  c.batch_size = 5;
  c.baseline = true;
  c.adam.amsgrad = true;
  c.max_episode_steps = 20;
  c.seed = 3;
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto env = pqrl::envs::make("CartPole-v1");
  pqrl::Rng rng(1);
  const policies::DnnPolicy policy(policies::DnnConfig{4, {2}, 2, policies::Activation::tanh, 1.0},
                                   rng);
  rl::ReinforceTrainer trainer(*env, policy, config());
  try {
    trainer.restore(pqrl::parse_json_text(text, "checkpoint"));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  rl::ReinforceTrainer again(*env, policy, config());
  again.restore(pqrl::parse_json_text(trainer.checkpoint_json().dump(), "checkpoint"));
  if (again.episodes_done() != trainer.episodes_done() ||
      again.batches_done() != trainer.batches_done() ||
      again.policy().parameters() != trainer.policy().parameters() ||
      again.optimizer().steps() != trainer.optimizer().steps() ||
      again.curve().size() != trainer.curve().size()) {
    __builtin_trap();
  }
  return 0;
}
