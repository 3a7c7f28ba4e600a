// parse_json_text: refuses with std::invalid_argument or returns a document that prints
// (recursively, the step that overflowed the stack on deep input) and parses back equal.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "pqrl/core/json_read.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json j;
  try {
    j = pqrl::parse_json_text(text, "input", pqrl::JsonLimits{1 << 20, 16});
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string printed = j.dump();
  if (pqrl::parse_json_text(printed, "printed", pqrl::JsonLimits{1 << 22, 16}) != j) {
    __builtin_trap();
  }
  return 0;
}
