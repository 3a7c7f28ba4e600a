#include "pqrl/envs/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "pqrl/envs/acrobot.hpp"
#include "pqrl/envs/cart_pole.hpp"
#include "pqrl/envs/cliffwalk_pqc.hpp"
#include "pqrl/envs/cognitive_radio.hpp"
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

}  // namespace pqrl::envs
