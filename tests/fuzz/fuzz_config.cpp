// The separation config reader: refuses with std::invalid_argument, or returns a valid
// config whose JSON reads back to the same JSON, bit for bit.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "pqrl/core/json_read.hpp"
#include "pqrl/learners/experiment/config.hpp"

namespace experiment = pqrl::learners::experiment;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  experiment::ExperimentConfig config;
  try {
    config = experiment::config_from_json(pqrl::parse_json_text(text, "config"));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string once = experiment::to_json(config).dump();
  const auto back = experiment::config_from_json(pqrl::parse_json_text(once, "config"));
  if (experiment::to_json(back).dump() != once) __builtin_trap();
  (void)experiment::settings_hash(config);
  return 0;
}
