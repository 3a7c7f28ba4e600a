// Speed of REINFORCE training (learners/rl) with the paper's CartPole agent:
// SOFTMAX-PQC depth 5 (119 parameters), gradients at every step, batches of 10.
// The goal: 1,000 CartPole episodes in under 10 s on one core.
//   build/examples/bench_rl --benchmark_filter=Cartpole1000
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include "pqrl/core/random.hpp"
#include "pqrl/envs/registry.hpp"
#include "pqrl/learners/policies/dnn_policy.hpp"
#include "pqrl/learners/policies/pqc_policy.hpp"
#include "pqrl/learners/policies/presets.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace {

namespace policies = pqrl::learners::policies;

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
namespace rl = pqrl::learners::rl;

rl::TrainerConfig cartpole_config(long episodes, int threads) {
  rl::TrainerConfig config;  // Table 2, CartPole-v1 SOFTMAX-PQC
  config.episodes = episodes;
  config.batch_size = 10;
  config.gamma = 1.0;
  config.learning_rates = {{"phi", 0.01}, {"theta", 0.01}, {"lambda", 0.1}, {"w", 0.1}};
  config.observation_scale = Eigen::Vector4d(2.4, 2.5, 0.21, 2.5);
  config.seed = pqrl::derive_seed(1, 1);
  config.threads = threads;
  return config;
}

/// Whole training runs (the learning curve is the same as `pqrl train --env
/// CartPole-v1 --model softmax --seed 1`); counters give steps and µs per step.
void train_cartpole(benchmark::State& state, long episodes, int threads) {
  const auto env = pqrl::envs::make("CartPole-v1");
  long steps = 0;
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_seconds();
    pqrl::Rng init(pqrl::derive_seed(1, 0));
    const auto policy =
        policies::make_pqc_policy(policies::preset_model("cartpole-softmax", 5), init);
    rl::ReinforceTrainer trainer(*env, *policy, cartpole_config(episodes, threads));
    trainer.run();
    steps = 0;
    for (const auto& r : trainer.curve()) steps += r.length;
    benchmark::DoNotOptimize(trainer.policy().parameters().data());
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    cpu += process_cpu_seconds() - cpu0;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(steps);
  // Wall and CPU time per agent step (CPU time is what counts on a loaded machine;
  // with 2 threads it adds both cores' time).
  state.counters["us_per_step_wall"] = 1e6 * wall / (runs * static_cast<double>(steps));
  state.counters["us_per_step_cpu"] = 1e6 * cpu / (runs * static_cast<double>(steps));
  state.counters["episodes_per_s_wall"] = static_cast<double>(episodes) * runs / wall;
}

void BM_Cartpole1000EpisodesSoftmaxDepth5(benchmark::State& state) {
  train_cartpole(state, 1000, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Cartpole1000EpisodesSoftmaxDepth5)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_Cartpole100EpisodesSoftmaxDepth5(benchmark::State& state) {
  train_cartpole(state, 100, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Cartpole100EpisodesSoftmaxDepth5)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// One agent step of the trainer's inner loop: π(·|s), sample, ∇ log π (cached forward).
void BM_SoftmaxPqcStepCartpoleDepth5(benchmark::State& state) {
  pqrl::Rng init(3);
  const auto policy =
      policies::make_pqc_policy(policies::preset_model("cartpole-softmax", 5), init);
  pqrl::Rng rng(4);
  Eigen::VectorXd s(4), probs, grad;
  s << 0.1, -0.2, 0.3, 0.05;
  for (auto _ : state) {
    const int a = pqrl::learners::sample_action(*policy, s, rng, probs);
    benchmark::DoNotOptimize(policy->grad_log_prob(s, a, grad));
    s[0] += 1e-9;  // a new input every step, as in an episode
  }
}
BENCHMARK(BM_SoftmaxPqcStepCartpoleDepth5);

/// The same step for the paper's DNN (2 inputs, 4 hidden layers of 16, 2 actions).
void BM_DnnStepPaperNetwork(benchmark::State& state) {
  pqrl::Rng init(3);
  policies::DnnPolicy policy(
      policies::DnnConfig{2, {16, 16, 16, 16}, 2, policies::Activation::relu, 1.0}, init);
  pqrl::Rng rng(4);
  Eigen::VectorXd s(2), probs, grad;
  s << 0.1, -0.2;
  for (auto _ : state) {
    const int a = pqrl::learners::sample_action(policy, s, rng, probs);
    benchmark::DoNotOptimize(policy.grad_log_prob(s, a, grad));
    s[0] += 1e-9;
  }
}
BENCHMARK(BM_DnnStepPaperNetwork);

}  // namespace

BENCHMARK_MAIN();
