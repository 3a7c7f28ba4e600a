#pragma once
/// \file
/// Environments by name, each wrapped in its standard TimeLimit, as gymnasium.make does.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/envs/env.hpp"
#include "pqrl/envs/mountain_car.hpp"

namespace pqrl::envs {

/// Options of make(); each applies to the environments named in its comment and is
/// ignored by the others.
struct EnvOptions {
  /// MountainCar-v0: Gymnasium's −1 per step, or the paper's −1 + height.
  MountainCarReward mountain_car_reward = MountainCarReward::standard;
  /// All: overrides the standard time limit (horizon); must be ≥ 1.
  std::optional<int> max_steps;
  /// CognitiveRadio: the number of channels n (the paper uses 2 … 5).
  int num_channels = 4;
  /// CognitiveRadio: end the episode at this many collisions (Chen et al.'s code: 3); 0 = never.
  int max_collisions = 0;
  /// SL-PQC, Cliffwalk-PQC: states with |π_env(0|s) − 1/2| below it are never shown.
  double margin = 0.1;
  /// SL-PQC, Cliffwalk-PQC: the environment's seed, which fixes the generating PQC
  /// (PqcLabeller::from_seed) and Cliffwalk-PQC's path.
  std::uint64_t pqc_seed = 0;
  /// Cliffwalk-PQC: the number of states on the path.
  int path_length = 20;
};

/// The standard time limit of an environment id: CartPole-v1 500, MountainCar-v0 200,
/// Acrobot-v1 500, SL-PQC 20, Cliffwalk-PQC 20, CognitiveRadio 100. Throws
/// std::invalid_argument for an unknown id.
int standard_time_limit(std::string_view id);

/// A new environment `id` (one of env_ids()) in a TimeLimit of options.max_steps or
/// the standard limit. Throws std::invalid_argument for an unknown id (naming it) or
/// bad options.
std::unique_ptr<Env> make(std::string_view id, const EnvOptions& options = {});

/// The ids make() accepts, in a fixed order.
std::vector<std::string> env_ids();

/// Parses "standard" or "height"; throws std::invalid_argument naming anything else.
MountainCarReward parse_mountain_car_reward(std::string_view text);

}  // namespace pqrl::envs
