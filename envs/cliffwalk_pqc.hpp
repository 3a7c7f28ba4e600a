#pragma once
/// \file
/// Cliffwalk-PQC (Sec. 4.2 of the paper; our reading): walking a fixed path of states
/// labelled by a PQC-generated function, where a wrong step falls off the cliff.

#include <vector>

#include "pqrl/envs/env.hpp"
#include "pqrl/envs/pqc_labeller.hpp"

namespace pqrl::envs {

/// A fixed path of `path_length` states s_0 … s_{L−1}, each drawn like SL-PQC's
/// (uniform on [0, 2π)², margin-filtered) from Rng(derive_seed(pqc_seed, 1)), the
/// generating PQC being PqcLabeller::from_seed(pqc_seed): so the environment's seed
/// fixes both. Episodes start at s_0 (reset's seed is ignored: nothing is random).
/// At s_i the correct action f(s_i) moves to s_{i+1} with reward +1; the correct
/// action at the last state ends the walk (terminated, observation s_{L−1}); a wrong
/// action gives −1 and terminates, the observation staying s_i. The horizon of 20 is
/// a TimeLimit (make adds it). Observation = s_i (float64); state() = (i).
class CliffwalkPqc final : public Env {
 public:
  static constexpr double default_margin = 0.1;
  static constexpr int default_path_length = 20;

  /// Throws std::invalid_argument for a bad margin (see SlPqc) or path_length < 1.
  explicit CliffwalkPqc(std::uint64_t pqc_seed = 0, double margin = default_margin,
                        int path_length = default_path_length);

  std::string id() const override { return "Cliffwalk-PQC"; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  Eigen::VectorXd reset() override;
  /// Throws std::logic_error before reset / after termination, std::out_of_range for an action ∉
  /// {0, 1}.
  StepResult step(int action) override;
  int num_actions() const override { return 2; }
  /// [0, 2π]².
  BoxSpace observation_space() const override;
  std::unique_ptr<Env> clone() const override { return std::make_unique<CliffwalkPqc>(*this); }
  /// (i), the index of the current state on the path.
  Eigen::VectorXd state() const override;
  /// Starts at path index state[0] (an integer in [0, L)); throws std::invalid_argument otherwise.
  Eigen::VectorXd set_state(const Eigen::VectorXd& state) override;

  const PqcLabeller& labeller() const { return labeller_; }
  double margin() const { return margin_; }
  /// The path's states, in order.
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  /// f(s_i) for each state of the path.
  const std::vector<int>& correct_actions() const { return correct_; }

 private:
  PqcLabeller labeller_;
  double margin_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<int> correct_;
  int position_ = 0;
  bool running_ = false;
};

}  // namespace pqrl::envs
