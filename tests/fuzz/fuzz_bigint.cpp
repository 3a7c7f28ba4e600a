// The decimal big-integer parser: accepts exactly [-]digits+, and what it accepts prints
// back as the same number (leading zeros and "-0" aside).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "pqrl/dlp/bigint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pqrl::dlp::BigInt x;
  try {
    x = pqrl::dlp::parse_bigint(text, "--p");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // Canonical form of the accepted text: sign, digits without leading zeros.
  const bool negative = text.front() == '-';
  std::string_view digits = text.substr(negative ? 1 : 0);
  while (digits.size() > 1 && digits.front() == '0') digits.remove_prefix(1);
  std::string expected = (negative && digits != "0" ? "-" : "") + std::string(digits);
  if (pqrl::dlp::to_string(x) != expected) __builtin_trap();
  if (pqrl::dlp::parse_bigint(expected) != x) __builtin_trap();
  return 0;
}
