#pragma once
/// \file
/// Configuration of the separation experiment: the grid (bits × environment × agent
/// × seed), the master seed every child seed derives from, and the settings of
/// each environment and agent. A config is plain JSON; fields left out take the
/// defaults below, unknown fields are refused (a typo must not silently change a run).

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pqrl/core/random.hpp"
#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/agents/boosting.hpp"

namespace pqrl::learners::experiment {

/// The most Monte-Carlo evaluation episodes per cell (sl and cliffwalk): 10^6 is 1,000
/// times the default and gives confidence intervals of ±0.001; more is almost surely
/// a typo that would keep a cell running for hours.
constexpr std::uint64_t max_eval_episodes = 1'000'000;
/// The most Deterministic-DLP instances per cell: 10,000 is 200 times the default.
constexpr std::uint64_t max_instances = 10'000;

/// SL-DLP settings (Lemma 4).
struct SlSettings {
  double gamma = 0.9;
  /// Episode length H.
  int horizon = 1;
  /// Interaction budget of learn(), in steps, the same for every agent; 0: what the
  /// quantum agent needs (its train size × votes).
  std::uint64_t train_steps = 0;
  /// Monte-Carlo evaluation episodes, in [1, max_eval_episodes].
  std::uint64_t eval_episodes = 1000;
};

/// Cliffwalk-DLP settings (Lemma 5).
struct CliffwalkSettings {
  double gamma = 0.9;
  /// Slip probability δ.
  double delta = 0.9;
  /// Truncation of evaluation episodes: the discounted return misses at most
  /// γ^horizon/(1−γ) (0.9^100/0.1 ≈ 3e-4).
  std::uint64_t horizon = 100;
  /// As SlSettings::train_steps.
  std::uint64_t train_steps = 0;
  std::uint64_t eval_episodes = 300;
  /// The exact value of Eq. (11) is computed for p below this (all p − 1 states visited).
  std::uint64_t exact_max_p = 1u << 17;
  /// Cliffwalk cells run only for bits ≤ max_bits (in [8, 4096]): on a safe prime the
  /// environment solves a log for every deterministic move (a 128-bit table takes
  /// ~45 s of CPU, each further log ~20 ms, ~3,000 per quantum cell), which the
  /// five-minute default cannot afford beyond 64 bits; the documented larger run
  /// sets 128.
  long max_bits = 64;
};

/// Deterministic-DLP settings (Lemma 6).
struct DeterministicSettings {
  /// Training states k of the chain; 0: quantum train_size × segments.
  std::uint64_t chain = 0;
  /// Instances (T, x_k) evaluated per cell, one episode each; in [1, max_instances].
  std::uint64_t instances = 50;
};

/// The simulated quantum agents (Lemmas 4–6 with the explicit SVM of Appendix J).
struct QuantumSettings {
  /// "proposed": train size, k and R from the Theorem 2 calculator's proposal at
  /// (n, epsilon, delta); "manual": the fields below.
  std::string parameters = "proposed";
  /// Accuracy target 1 − ε and failure probability δ of one classifier, as the
  /// Theorem 2 calculator is asked for them (the lemmas' "0.99 with probability 2/3"
  /// is δ = 1/3; δ = 0.05 costs 2× the training points and lets M = 3 reach δ′).
  double epsilon = 0.01;
  double delta = 0.05;
  /// δ′ of Appendix I.2: the majority vote of M classifiers must succeed with
  /// probability 1 − δ′; 1/99 makes (1 − δ′)·0.99 = 0.98 (Lemma 6).
  double boost_delta = agents::lemma6_boost_delta;
  /// Manual parameters: training-set size per classifier, t (k = n − t·log2 n), noise.
  std::uint64_t train_size = 512;
  double t = 2.0;
  std::string noise = "shots";
  std::uint64_t shots = 1000000;
  /// Classifiers M in the majority vote (SL and Cliffwalk boosting, Deterministic-DLP's
  /// M segments): 0 = from the formula, agents::boosting_votes(1 − delta, boost_delta)
  /// (the smallest odd M whose binomial tail is ≤ δ′); an odd number overrides it.
  int votes = 0;
  /// Cap on the training-set size the calculator may propose (keeps runs bounded).
  std::uint64_t max_train_size = 4096;
};

/// The DLP-solving classical agent.
struct DlpSolverSettings {
  /// The agent's budget for a cell (learning and acting), budget(n) = C·n^k group
  /// operations for n-bit p (agents::polynomial_budget): C > 0 and k ≥ 0. The
  /// defaults put the crossover inside the default bit range (docs/separation.md).
  double budget_c = 20000.0;
  double budget_k = 2.0;
  /// Labelled states it solves to locate s.
  std::uint64_t train_size = 256;
};

/// The REINFORCE-trained DNN on the bits of x.
struct DnnSettings {
  std::vector<int> hidden = {16, 16};
  double learning_rate = 0.01;
  int batch_size = 10;
};

/// The whole experiment.
struct ExperimentConfig {
  std::uint64_t master_seed = 20211206;
  std::vector<long> bits = {8, 16, 32, 64, 128};
  std::vector<agents::EnvKind> envs = {agents::EnvKind::sl, agents::EnvKind::cliffwalk,
                                       agents::EnvKind::deterministic};
  std::vector<std::string> agents = {"quantum",           "dlp-solver", "random", "tabular",
                                     "nearest-neighbour", "linear",     "dnn"};
  /// Independent seeds (instances) per (bits, env, agent).
  int seeds = 2;
  /// Prime family per environment: "safe" (p = 2q+1, DLP hard; Cliffwalk labels its
  /// moves through its own index-calculus precomputation) or "smooth" (p − 1 smooth,
  /// DLP easy).
  std::map<std::string, std::string> primes = {
      {"sl", "safe"}, {"cliffwalk", "safe"}, {"deterministic", "safe"}};
  SlSettings sl;
  CliffwalkSettings cliffwalk;
  DeterministicSettings deterministic;
  QuantumSettings quantum;
  DlpSolverSettings dlp_solver;
  DnnSettings dnn;
};

/// The M of the majority vote this config uses: quantum.votes, or the formula when it
/// is 0; `source` (may be null) receives "config" or "formula (…)".
int quantum_votes(const QuantumSettings& settings, std::string* source = nullptr);

/// Every agent name the experiment knows.
const std::vector<std::string>& known_agents();

/// Throws std::invalid_argument naming the first bad field (bits < 8 or > 4096,
/// unknown agent or prime family, γ/δ out of range, empty lists, seeds < 1, ...).
void validate(const ExperimentConfig& config);

/// The config as JSON (every field, canonical order).
nlohmann::json to_json(const ExperimentConfig& config);
/// Reads a config, taking defaults for missing fields; every number is read with its
/// integrality and the range of its field's type checked (votes 4294967297 or
/// train_steps -1 are refused, not narrowed). Throws std::invalid_argument
/// "CONTEXT: …" for unknown fields, values of the wrong type or range, naming the
/// field path, and for configs validate() refuses.
ExperimentConfig config_from_json(const nlohmann::json& json, std::string_view context = "config");
/// config_from_json() of a file read by parse_json_file (size and depth limits);
/// messages name the file. Throws std::runtime_error when it cannot be read.
ExperimentConfig read_config_file(const std::filesystem::path& path);

/// The embedded default: runs in about two minutes on 2 cores.
ExperimentConfig default_config();

/// 64-bit FNV-1a of a text (core/random.hpp; used for seed streams and hashes).
using pqrl::fnv1a;
/// Hash of the canonical JSON of everything that affects a cell's result (not the grid
/// lists): cells are reused on resume and merged only under the same hash.
std::string settings_hash(const ExperimentConfig& config);

}  // namespace pqrl::learners::experiment
