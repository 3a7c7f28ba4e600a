#pragma once
/// \file
/// The experiment's connection to the real world of pqrl: instances built from
/// dlp/ (seeded safe or smooth primes, a random generator, a random concept s) and
/// envs/dlp/ (SL-DLP, Cliffwalk-DLP, Deterministic-DLP), and the agents of
/// learners/agents/ configured from the ExperimentConfig. The quantum agent is the
/// only one given a learners::svm::SimulationOracle, attached to its environment.

#include <filesystem>

#include "pqrl/learners/experiment/runner.hpp"

namespace pqrl::learners::experiment {

/// Smoothness bound of the smooth primes: 2^min(16, bits − 3) (dlp::random_smooth_prime's range).
std::uint64_t smoothness_bound(long bits);

/// Quantum-agent parameters for n-bit p − 1: train size per classifier, k and shots,
/// from the Theorem 2 calculator's proposal (capped at max_train_size; k = 1 where
/// the proposal has no valid k) or from the manual fields.
struct QuantumParameters {
  std::uint64_t train_size = 0;
  long k = 1;
  std::uint64_t shots = 0;
  /// "proposed", "proposed (train size capped)", "proposed (no valid k: k = 1)" or "manual".
  std::string source;
};
QuantumParameters quantum_parameters(const QuantumSettings& settings, const dlp::BigInt& order);

/// The factory run_experiment uses by default. Environments that label states by
/// their logs (Cliffwalk-DLP on a safe prime) get their index-calculus table from
/// `cache_dir` (built and saved there once per instance, envs/dlp/dlog_precomputation.hpp;
/// empty: built in memory), shared by every cell of the instance in this process
/// (the factory and its copies hold one table per instance). The table and its cost
/// are the environment's: no agent is given it.
InstanceFactory default_instance_factory(std::filesystem::path cache_dir = {});

/// The cache folder of a run into `out`: $PQRL_CACHE when set and not empty, else
/// `out`/cache.
std::filesystem::path default_cache_dir(const std::filesystem::path& out);

}  // namespace pqrl::learners::experiment
