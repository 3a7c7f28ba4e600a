// The paper's CartPole agent through the library alone: the environment and the
// SOFTMAX-PQC policy with the settings of Tables 2-3, trained by REINFORCE. Prints the
// mean return of the last 10 episodes, exactly what
//   pqrl train --env CartPole-v1 --model softmax --episodes 200 --seed 1
// prints (the test examples/train_cartpole_test.cpp checks it).
#include <fmt/format.h>

#include "pqrl/learners/rl/reinforce.hpp"
#include "pqrl/learners/rl/run_spec.hpp"

int main() {
  namespace rl = pqrl::learners::rl;
  rl::RunRequest request;
  request.env = "CartPole-v1";
  request.model = "softmax";
  request.episodes = 200;
  request.seed = 1;
  const rl::RunSpec spec = rl::paper_run_spec(request);  // Tables 2-3 for CartPole-v1

  const auto env = rl::make_env(spec);
  const auto policy = rl::make_policy(spec, *env);  // initialised from the run's seed
  rl::ReinforceTrainer trainer(*env, *policy, spec.trainer);
  trainer.run();

  fmt::print("{}\n", trainer.curve().back().mean_last_10);
  return 0;
}
