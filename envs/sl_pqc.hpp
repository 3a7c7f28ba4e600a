#pragma once
/// \file
/// SL-PQC (Sec. 4.2 of the paper; our reading): supervised learning of a PQC-generated
/// labelling function cast as an episodic RL task.

#include "pqrl/core/random.hpp"
#include "pqrl/envs/env.hpp"
#include "pqrl/envs/pqc_labeller.hpp"

namespace pqrl::envs {

/// Each step shows a fresh state s drawn uniformly from [0, 2π)² among those with
/// |π_env(0|s) − 1/2| ≥ margin; the agent answers with an action (a label): reward +1
/// if it is f(s) (PqcLabeller::label), −1 otherwise. Never terminates; the horizon of
/// 20 is a TimeLimit (make("SL-PQC") adds it). The generating PQC is fixed at
/// construction (by its seed, see PqcLabeller::from_seed); reset(seed) seeds only the
/// stream of states. Observation = state = s (float64).
class SlPqc final : public Env {
 public:
  static constexpr double default_margin = 0.1;

  /// The task of generating-PQC seed `pqc_seed`; throws std::invalid_argument for a
  /// margin outside [0, 0.5) or one no state reaches.
  explicit SlPqc(std::uint64_t pqc_seed = 0, double margin = default_margin);
  /// The task of an explicit generating PQC; same checks.
  SlPqc(PqcLabeller labeller, double margin);

  std::string id() const override { return "SL-PQC"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset, std::out_of_range for an action ∉ {0, 1}.
  StepResult step(int action) override;
  int num_actions() const override { return 2; }
  /// [0, 2π]².
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<SlPqc>(*this); }
  /// The current s.
  Eigen::VectorXd state() const override { return s_; }
  /// Shows `state` (2 finite components, any margin) next; throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  const PqcLabeller& labeller() const { return labeller_; }
  double margin() const { return margin_; }

 private:
  PqcLabeller labeller_;
  double margin_;
  Rng rng_;
  Eigen::VectorXd s_ = Eigen::VectorXd::Zero(2);
  int label_ = 0;  // f(s_), kept from the draw so a step evaluates the circuit only there
  bool running_ = false;
};

}  // namespace pqrl::envs
