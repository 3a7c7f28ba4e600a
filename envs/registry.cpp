#include "pqrl/envs/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>

#include "pqrl/core/random.hpp"
#include "pqrl/dlp/primes.hpp"
#include "pqrl/envs/acrobot.hpp"
#include "pqrl/envs/cart_pole.hpp"
#include "pqrl/envs/cliffwalk_pqc.hpp"
#include "pqrl/envs/cognitive_radio.hpp"
#include "pqrl/envs/dlp/cliffwalk_dlp.hpp"
#include "pqrl/envs/dlp/deterministic_dlp.hpp"
#include "pqrl/envs/dlp/sl_dlp.hpp"
#include "pqrl/envs/sl_pqc.hpp"

namespace pqrl::envs {

namespace {

struct Entry {
  std::string_view id;
  int time_limit;
};

constexpr Entry entries[] = {
    {"CartPole-v1", 500}, {"MountainCar-v0", 200}, {"Acrobot-v1", 500},
    {"SL-PQC", 20},       {"Cliffwalk-PQC", 20},   {"CognitiveRadio", 100},
};

[[noreturn]] void unknown(std::string_view where, std::string_view id) {
  for (const auto& dlp_id : dlp_env_ids()) {
    if (id == dlp_id) {
      throw std::invalid_argument(fmt::format(
          "{}: '{}' is a DLP environment (it observes integers, not real vectors)", where, id));
    }
  }
  throw std::invalid_argument(fmt::format("{}: unknown environment '{}' (known: {})", where, id,
                                          fmt::join(env_ids(), ", ")));
}

std::unique_ptr<Env> make_raw(std::string_view id, const EnvOptions& options) {
  if (id == "CartPole-v1") return std::make_unique<CartPole>();
  if (id == "MountainCar-v0") return std::make_unique<MountainCar>(options.mountain_car_reward);
  if (id == "Acrobot-v1") return std::make_unique<Acrobot>();
  if (id == "SL-PQC") return std::make_unique<SlPqc>(options.pqc_seed, options.margin);
  if (id == "Cliffwalk-PQC") {
    return std::make_unique<CliffwalkPqc>(options.pqc_seed, options.margin, options.path_length);
  }
  if (id == "CognitiveRadio")
    return std::make_unique<CognitiveRadio>(options.num_channels, options.max_collisions);
  unknown("environment", id);
}

int time_limit_of(std::string_view where, std::string_view id) {
  for (const auto& entry : entries) {
    if (entry.id == id) return entry.time_limit;
  }
  unknown(where, id);
}

}  // namespace

int standard_time_limit(std::string_view id) { return time_limit_of("standard_time_limit", id); }

std::unique_ptr<Env> make(std::string_view id, const EnvOptions& options) {
  const int limit = time_limit_of("environment", id);
  if (options.max_steps && *options.max_steps < 1) {
    throw std::invalid_argument(
        fmt::format("environment: max_steps {} must be at least 1", *options.max_steps));
  }
  return std::make_unique<TimeLimit>(make_raw(id, options), options.max_steps.value_or(limit));
}

std::vector<std::string> env_ids() {
  std::vector<std::string> ids;
  for (const auto& entry : entries) ids.emplace_back(entry.id);
  return ids;
}

MountainCarReward parse_mountain_car_reward(std::string_view text) {
  if (text == "standard") return MountainCarReward::standard;
  if (text == "height") return MountainCarReward::height;
  throw std::invalid_argument(
      fmt::format("parse_mountain_car_reward: '{}' is neither 'standard' nor 'height'", text));
}

std::uint64_t dlp_smoothness_bound(long bits) {
  return std::uint64_t{1} << std::clamp<long>(bits - 3, 0, 16);
}

DlpInstance draw_dlp_instance(long bits, PrimeFamily family, std::uint64_t seed) {
  Rng rng(seed);
  std::optional<dlp::Group> group;
  switch (family) {
    case PrimeFamily::safe: {
      dlp::PrimeWithFactorization prime = dlp::random_safe_prime(bits, rng);
      group.emplace(prime.p, prime.p_minus_1);
      break;
    }
    case PrimeFamily::smooth: {
      dlp::PrimeWithFactorization prime =
          dlp::random_smooth_prime(bits, dlp_smoothness_bound(bits), rng);
      group.emplace(prime.p, prime.p_minus_1);
      break;
    }
    case PrimeFamily::any:
      group.emplace(dlp::random_prime(bits, rng));
      break;
  }
  dlp::BigInt g = group->random_generator(rng);
  dlp::BigInt s = dlp::random_below(rng, group->order());
  return {std::move(*group), std::move(g), std::move(s)};
}

PrimeFamily parse_prime_family(std::string_view text) {
  for (auto family : {PrimeFamily::safe, PrimeFamily::smooth, PrimeFamily::any}) {
    if (text == prime_family_name(family)) return family;
  }
  throw std::invalid_argument(fmt::format("prime family '{}' is none of safe, smooth, any", text));
}

std::string_view prime_family_name(PrimeFamily family) {
  switch (family) {
    case PrimeFamily::safe:
      return "safe";
    case PrimeFamily::smooth:
      return "smooth";
    case PrimeFamily::any:
      return "any";
  }
  return "unknown";
}

namespace {

DlpKind dlp_kind_of(std::string_view id) {
  try {
    return parse_dlp_kind(id);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(fmt::format("DLP environment: unknown environment '{}' (known: {})",
                                            id, fmt::join(dlp_env_ids(), ", ")));
  }
}

PrimeFamily default_family(DlpKind kind) {
  return kind == DlpKind::cliffwalk ? PrimeFamily::smooth : PrimeFamily::safe;
}

std::unique_ptr<DlpEnv> make_dlp_raw(DlpKind kind, const EnvOptions& options) {
  DlpInstance instance = draw_dlp_instance(
      options.bits, options.prime.value_or(default_family(kind)), options.instance_seed);
  switch (kind) {
    case DlpKind::sl: {
      SlDlpConfig c;
      c.horizon = options.horizon;
      c.gamma = options.gamma.value_or(c.gamma);
      return std::make_unique<SlDlp>(std::move(instance.group), std::move(instance.g),
                                     std::move(instance.s), c);
    }
    case DlpKind::cliffwalk: {
      CliffwalkDlpConfig c;
      c.delta = options.delta;
      c.gamma = options.gamma.value_or(c.gamma);
      return std::make_unique<CliffwalkDlp>(std::move(instance.group), std::move(instance.g),
                                            std::move(instance.s), c);
    }
    case DlpKind::deterministic: {
      DeterministicDlpConfig c;
      c.k = options.k;
      c.gamma = options.gamma.value_or(c.gamma);
      return std::make_unique<DeterministicDlp>(std::move(instance.group), std::move(instance.g),
                                                std::move(instance.s), c);
    }
  }
  throw std::logic_error("DLP environment: unknown kind");
}

std::string number_text(double x) { return fmt::format("{}", x); }

}  // namespace

std::unique_ptr<DlpEnv> make_dlp(std::string_view id, const EnvOptions& options) {
  const DlpKind kind = dlp_kind_of(id);
  if (options.max_steps && *options.max_steps < 1) {
    throw std::invalid_argument(
        fmt::format("{}: max_steps {} must be at least 1", dlp_kind_id(kind), *options.max_steps));
  }
  auto env = make_dlp_raw(kind, options);
  if (options.max_steps) return std::make_unique<DlpTimeLimit>(std::move(env), *options.max_steps);
  return env;
}

std::vector<std::string> dlp_env_ids() {
  std::vector<std::string> ids;
  for (auto kind : {DlpKind::sl, DlpKind::cliffwalk, DlpKind::deterministic})
    ids.emplace_back(dlp_kind_id(kind));
  return ids;
}

std::vector<EnvOptionInfo> dlp_env_options(std::string_view id) {
  const DlpKind kind = dlp_kind_of(id);
  const EnvOptions defaults;
  std::vector<EnvOptionInfo> list = {
      {"bits", std::to_string(defaults.bits), true, "bit length of p"},
      {"prime", std::string(prime_family_name(default_family(kind))), false,
       "prime family: safe, smooth or any"},
      {"seed", std::to_string(defaults.instance_seed), true,
       "seed of the instance (p, g, s); env replay also resets with it"},
  };
  switch (kind) {
    case DlpKind::sl:
      list.push_back({"gamma", number_text(SlDlpConfig{}.gamma), true, "discount"});
      list.push_back({"horizon", std::to_string(defaults.horizon), true, "episode length H"});
      break;
    case DlpKind::cliffwalk:
      list.push_back({"delta", number_text(defaults.delta), true, "slip probability"});
      list.push_back({"gamma", number_text(CliffwalkDlpConfig{}.gamma), true, "discount"});
      break;
    case DlpKind::deterministic:
      list.push_back({"gamma", number_text(DeterministicDlpConfig{}.gamma), true,
                      "discount; the test reward is gamma^-k"});
      list.push_back({"k", std::to_string(defaults.k), true, "training states on the chain"});
      break;
  }
  return list;
}

}  // namespace pqrl::envs
