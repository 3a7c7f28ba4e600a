#include "pqrl/learners/agents/collect.hpp"

#include <set>

namespace pqrl::learners::agents {

std::vector<LabelledState> collect_labelled_states(envs::DlpEnv& env, std::uint64_t step_budget,
                                                   Rng& rng, const CollectOptions& options) {
  std::vector<LabelledState> examples;
  std::set<dlp::BigInt> seen;
  auto full = [&] { return options.max_examples != 0 && examples.size() >= options.max_examples; };
  auto add = [&](const dlp::BigInt& x, int label) {
    if (options.distinct && !seen.insert(x).second) return;
    examples.push_back({x, label});
  };

  std::uint64_t steps = 0;
  bool first_reset = true;
  while (steps < step_budget && !full()) {
    envs::DlpObservation observation = first_reset ? env.reset(rng()) : env.reset();
    first_reset = false;
    bool done = false;
    while (!done && steps < step_budget && !full()) {
      const int action = static_cast<int>(uniform_below(rng, 2));
      const envs::DlpStepResult result = env.step(action);
      ++steps;
      const bool labelled = observation.label != 0;
      if (labelled) {
        add(observation.x, observation.label);
      } else if (observation.x != 0) {  // x = 0 is Deterministic-DLP's limbo: nothing to learn
        if (auto label = env.label_from_reward(action, result.reward, false))
          add(observation.x, *label);
      }
      done = result.done() || options.first_step_only;
      observation = result.observation;
    }
  }
  return examples;
}

}  // namespace pqrl::learners::agents
