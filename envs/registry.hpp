#pragma once
/// \file
/// Environments by name. The real-vector ones (make, env_ids) come each in its standard
/// TimeLimit, as gymnasium.make does; the DLP ones (make_dlp, dlp_env_ids) are drawn
/// from an instance seed (prime, generator, secret) and come unwrapped, so that a
/// simulation oracle can be attached to them (wrappers do not forward the log record),
/// or in a DlpTimeLimit when options.max_steps is set.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/dlp/group.hpp"
#include "pqrl/envs/dlp/dlp_env.hpp"
#include "pqrl/envs/env.hpp"
#include "pqrl/envs/mountain_car.hpp"

namespace pqrl::envs {

/// Prime families of the DLP instances.
enum class PrimeFamily {
  /// p = 2q + 1, q prime: discrete logs classically hard.
  safe,
  /// p − 1 is 2^min(16, bits − 3)-smooth: discrete logs easy (Pohlig–Hellman).
  smooth,
  /// A uniformly random prime of the bit length (p − 1 factored by dlp::Group).
  any,
};

/// Options of make() and make_dlp(); each applies to the environments named in its comment and is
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
  /// DLP environments: bit length of p.
  long bits = 32;
  /// DLP environments: the prime family; unset: safe for SL-DLP-v0 and
  /// Deterministic-DLP-v0, smooth for Cliffwalk-DLP-v0 (its moves need log_g(i+1)).
  std::optional<PrimeFamily> prime;
  /// DLP environments: seed of the instance (p, g, s), drawn by draw_dlp_instance.
  std::uint64_t instance_seed = 0;
  /// SL-DLP-v0, Cliffwalk-DLP-v0: discount γ; unset: the environment's default
  /// (SL-DLP 1, Cliffwalk-DLP 0.9).
  std::optional<double> gamma;
  /// Cliffwalk-DLP-v0: slip probability δ.
  double delta = 0.86;
  /// SL-DLP-v0: episode length H.
  int horizon = 1;
  /// Deterministic-DLP-v0: number of training states k.
  int k = 64;
};

/// A DLP instance: the group Z_p^*, a generator g and the concept's secret s.
struct DlpInstance {
  dlp::Group group;
  dlp::BigInt g;
  dlp::BigInt s;
};

/// Smoothness bound of the smooth primes of `bits` bits: 2^min(16, bits − 3).
std::uint64_t dlp_smoothness_bound(long bits);

/// The instance of `seed`: Rng(seed) draws the prime of `family` (safe:
/// dlp::random_safe_prime; smooth: dlp::random_smooth_prime with
/// dlp_smoothness_bound(bits); any: dlp::random_prime), then a uniform generator, then
/// s uniform in [0, p−2]. The separation experiment draws its instances this way.
/// Throws std::invalid_argument for a bit length the family does not support.
DlpInstance draw_dlp_instance(long bits, PrimeFamily family, std::uint64_t seed);

/// Parses "safe", "smooth" or "any"; throws std::invalid_argument naming anything else.
PrimeFamily parse_prime_family(std::string_view text);
/// "safe", "smooth" or "any".
std::string_view prime_family_name(PrimeFamily family);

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

/// A new DLP environment `id` (one of dlp_env_ids(), or its short name sl, cliffwalk,
/// deterministic) on draw_dlp_instance(options.bits, family, options.instance_seed),
/// configured from options (bits, prime, instance_seed, gamma, delta, horizon, k), in
/// a DlpTimeLimit when options.max_steps is set. Throws std::invalid_argument for an
/// unknown id (naming it) or bad options, std::domain_error from the instance.
std::unique_ptr<DlpEnv> make_dlp(std::string_view id, const EnvOptions& options = {});

/// The ids make_dlp() accepts: SL-DLP-v0, Cliffwalk-DLP-v0, Deterministic-DLP-v0.
std::vector<std::string> dlp_env_ids();

/// One option a DLP environment takes, with its default, for listings.
struct EnvOptionInfo {
  /// The command line's flag without dashes, e.g. "bits", "prime", "delta".
  std::string name;
  /// The default value as text ("32", "safe", "0.86").
  std::string default_value;
  /// Whether default_value is a number.
  bool numeric = true;
  /// What it sets.
  std::string meaning;
};

/// The options DLP environment `id` takes (make_dlp's fields it reads, named as the
/// command line names them), in a fixed order; throws std::invalid_argument for an
/// unknown id.
std::vector<EnvOptionInfo> dlp_env_options(std::string_view id);

/// Parses "standard" or "height"; throws std::invalid_argument naming anything else.
MountainCarReward parse_mountain_car_reward(std::string_view text);

}  // namespace pqrl::envs
