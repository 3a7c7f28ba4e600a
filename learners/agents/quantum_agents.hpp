#pragma once
/// \file
/// The simulated quantum agents of Lemmas 4–6, built exactly as the proofs build
/// them on the explicit quantum SVM of Appendix J (learners/svm/):
///  - SL-DLP (Lemma 4): collect `votes × train_size` length-1 interactions, infer
///    each label from the reward, train `votes` classifiers by argmin (Appendix K) on
///    disjoint training sets, act by their majority vote (boosting, O(log 1/δ) votes);
///  - Cliffwalk-DLP (Lemma 5, H.3.2): collect *distinct* labelled states from the
///    first step of each episode (uniform initial states), then the same learner;
///  - Deterministic-DLP (Lemma 6, I.2): split the episode's training chain T into
///    M = votes segments, train M classifiers, label the test state by majority vote.
///
/// Where the simulation stands in for the quantum computer: the classifiers' overlaps
/// |⟨φ(x)|φ_{s'}⟩|² need log_g(x) inside the feature map (a quantum computer gets it
/// from Shor's algorithm); our agents read it from their svm::SimulationOracle, which
/// the experiment attaches to the environment. Nothing else in the agent uses the
/// oracle, and no classical agent has one.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pqrl/learners/agents/agent.hpp"
#include "pqrl/learners/svm/argmin_training.hpp"
#include "pqrl/learners/svm/noise.hpp"
#include "pqrl/learners/svm/simulation_oracle.hpp"

namespace pqrl::learners::agents {

/// Hyper-parameters of the quantum agents.
struct QuantumAgentConfig {
  /// Training points per classifier (n^c of Theorem 2).
  std::uint64_t train_size = 256;
  /// Classifiers in the majority vote (odd, ≥ 1): boosting in SL/Cliffwalk, M in Deterministic.
  int votes = 3;
  /// k of the feature states (Δ = 2^{k+1}/(p−1)).
  long k = 1;
  /// Noise of each overlap estimate (R shots or the bounded model).
  svm::NoiseModel noise{};
  /// Threads of argmin training (the result does not depend on it).
  int threads = 1;
};

/// The Lemma 4/5/6 agent (which one follows from the environment's kind).
class QuantumAgent final : public Agent {
 public:
  /// `oracle` must already be attached to the environment the agent will meet.
  /// Throws std::invalid_argument for train_size 0 or an even / non-positive vote count.
  QuantumAgent(std::unique_ptr<svm::SimulationOracle> oracle, QuantumAgentConfig config);

  std::string name() const override { return "quantum"; }
  void learn(envs::DlpEnv& env, std::uint64_t step_budget, Rng& rng) override;
  void begin_episode() override;
  int act(const envs::DlpObservation& observation, Rng& rng) override;
  /// Pr[majority of the noisy classifiers says +1] (exact, from each classifier's
  /// decision law); 1/2 before any classifier is trained.
  std::optional<double> probability_plus_one(const envs::DlpObservation& observation) override;
  nlohmann::json describe() const override;

  /// The trained classifiers (empty before training).
  const std::vector<svm::QuantumSvmClassifier>& classifiers() const { return classifiers_; }

 private:
  void train(const std::vector<LabelledState>& examples, Rng& rng);
  std::unique_ptr<svm::SimulationOracle> oracle_;
  QuantumAgentConfig config_;
  std::vector<svm::QuantumSvmClassifier> classifiers_;
  std::vector<double> losses_;
  std::vector<std::size_t> segment_sizes_;
  std::vector<LabelledState> chain_;  // Deterministic-DLP: this episode's training states
  bool deterministic_ = false;
  std::uint64_t train_seed_ = 0;
};

/// Probability that more than half of independent votes are +1, vote j being +1
/// with probability `plus[j]` (Poisson-binomial, exact DP); `plus` non-empty.
double majority_probability(const std::vector<double>& plus);

}  // namespace pqrl::learners::agents
