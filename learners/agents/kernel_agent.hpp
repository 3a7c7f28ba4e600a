#pragma once
/// \file
/// Liu et al.'s implicit quantum SVM (Appendix J.1) as a DLP agent, beside the
/// explicit one of quantum_agents.hpp: it gathers labelled states as the quantum agent
/// does (SL-DLP: length-1 interactions; Cliffwalk-DLP: distinct first states;
/// Deterministic-DLP: the episode's training chain), trains one soft-margin SVM on the
/// quantum kernel |⟨φ(x)|φ(x′)⟩|² estimated from R shots per entry (repaired to PSD),
/// and acts by the sign of its decision function, each kernel entry with fresh shots.
/// Opt-in in the separation experiment (agent name "quantum-kernel").
///
/// Where the simulation stands in for the quantum computer: as for the explicit agent,
/// the feature states need log_g(x), which the agent's svm::SimulationOracle supplies.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/svm/quantum_kernel.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"

namespace pqrl::learners::agents {

/// Hyper-parameters of the kernel agent.
struct KernelAgentConfig {
  /// Training points (the Gram matrix is dense: N² entries, an N³ eigensolver).
  std::uint64_t train_size = 512;
  /// k of the feature states, R per kernel entry (0: exact), repair and C.
  long k = 1;
  std::uint64_t shots = 0;
  svm::PsdRepair repair = svm::PsdRepair::clip;
  double c = 10.0;
};

/// The implicit-SVM agent for the three DLP environments.
class QuantumKernelAgent final : public Agent {
 public:
  /// `oracle` must already be attached to the environment the agent will meet.
  /// Throws std::invalid_argument for a missing oracle, train_size 0 or C ≤ 0.
  QuantumKernelAgent(std::unique_ptr<svm::SimulationOracle> oracle, KernelAgentConfig config);

  std::string name() const override { return "quantum-kernel"; }
  void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) override;
  void begin_episode() override;
  int act(const envs::DlpObservation& observation, Rng& rng) override;
  /// Exact (0 or 1) with the exact kernel (shots 0); nullopt with shot noise, whose
  /// law over the support vectors' estimates is not integrated out.
  std::optional<double> probability_plus_one(const envs::DlpObservation& observation) override;
  nlohmann::json describe() const override;

 private:
  void train(const std::vector<LabelledState>& examples);
  std::unique_ptr<svm::SimulationOracle> oracle_;
  KernelAgentConfig config_;
  std::optional<svm::QuantumKernelSvm> svm_;
  std::vector<LabelledState> chain_;  // Deterministic-DLP: this episode's training states
  bool deterministic_ = false;
  std::uint64_t train_seed_ = 0;
  std::size_t trained_on_ = 0;
};

}  // namespace pqrl::learners::agents
