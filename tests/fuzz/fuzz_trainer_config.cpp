// The trainer configuration of a run file: refuses with std::invalid_argument, or
// returns a valid config whose JSON reads back to the same JSON, bit for bit.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "pqrl/core/json_read.hpp"
#include "pqrl/learners/rl/reinforce.hpp"

namespace rl = pqrl::learners::rl;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rl::TrainerConfig config;
  try {
    config = rl::trainer_config_from_json(pqrl::parse_json_text(text, "run"));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string once = rl::to_json(config).dump();
  if (rl::to_json(rl::trainer_config_from_json(pqrl::parse_json_text(once, "run"))).dump() != once)
    __builtin_trap();
  return 0;
}
