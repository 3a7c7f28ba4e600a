#pragma once
/// \file
/// CognitiveRadio (Chen et al. 2020, the supplementary's Ref. [5] and Appendix E.3):
/// n radio channels, one occupied at a time, the occupied one cycling round-robin.

#include "pqrl/envs/env.hpp"

namespace pqrl::envs {

/// At step t (from 0) channel t mod n is occupied; the observation is its one-hot
/// vector (length n); the agent picks a channel (n actions): reward −1 if it picked
/// the occupied one (a collision), +1 otherwise. Deterministic: reset ignores its
/// seed. Never terminates unless `max_collisions` > 0 (Chen et al.'s code stops after
/// 3 collisions): then the step of the max_collisions-th collision terminates. The
/// horizon of 100 is a TimeLimit (make("CognitiveRadio") adds it).
class CognitiveRadio final : public Env {
 public:
  /// `num_channels` ≥ 2, `max_collisions` ≥ 0 (0: no limit); throws std::invalid_argument
  /// otherwise.
  explicit CognitiveRadio(int num_channels, int max_collisions = 0);

  std::string id() const override { return "CognitiveRadio"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset / after termination, std::out_of_range for an action ∉
  /// [0, n).
  StepResult step(int action) override;
  int num_actions() const override { return num_channels_; }
  /// [0, 1]^n.
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<CognitiveRadio>(*this); }
  /// (t, collisions so far), as doubles.
  Eigen::VectorXd state() const override;
  /// (t, collisions) with non-negative integer components (collisions below the
  /// limit, if any); throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  int num_channels() const { return num_channels_; }
  int max_collisions() const { return max_collisions_; }
  /// The channel occupied at the current step.
  int occupied_channel() const { return static_cast<int>(t_ % num_channels_); }

 private:
  Eigen::VectorXd observation() const;

  int num_channels_;
  int max_collisions_;
  long long t_ = 0;
  long long collisions_ = 0;
  bool running_ = false;
};

}  // namespace pqrl::envs
