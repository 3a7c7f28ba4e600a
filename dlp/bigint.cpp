#include "pqrl/dlp/bigint.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>
#include <vector>

namespace pqrl::dlp {

namespace {
// The text for a message: a line of input, not megabytes of it; bytes that do not print
// are shown as '?'.
std::string excerpt(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 40) out += fmt::format("... ({} characters)", text.size());
  return out;
}
}  // namespace

BigInt parse_bigint(std::string_view text, std::string_view what) {
  const std::size_t start = (!text.empty() && text.front() == '-') ? 1 : 0;
  bool ok = text.size() > start;
  for (std::size_t i = start; ok && i < text.size(); ++i) ok = text[i] >= '0' && text[i] <= '9';
  if (!ok)
    throw std::invalid_argument(
        fmt::format("{} '{}' is not a decimal integer", what, excerpt(text)));
  // NTL converts digit by digit (quadratic time): the cap keeps a bad input from hanging us.
  if (text.size() - start > max_decimal_digits) {
    throw std::invalid_argument(fmt::format("{} '{}' has {} digits, more than {}", what,
                                            excerpt(text), text.size() - start,
                                            max_decimal_digits));
  }
  return NTL::conv<BigInt>(std::string(text).c_str());
}

std::string to_string(const BigInt& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::uint64_t to_u64(const BigInt& value) {
  if (NTL::sign(value) < 0 || NTL::NumBits(value) > 64) {
    throw std::out_of_range(fmt::format("to_u64: {} is outside [0, 2^64)", to_string(value)));
  }
  unsigned char bytes[8] = {};
  NTL::BytesFromZZ(bytes, value, 8);  // little-endian
  std::uint64_t result = 0;
  for (int i = 7; i >= 0; --i) result = (result << 8) | bytes[i];
  return result;
}

BigInt from_u64(std::uint64_t value) {
  unsigned char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(value >> (8 * i));
  return NTL::ZZFromBytes(bytes, 8);
}

namespace {
// `bits` uniformly random bits as a non-negative BigInt.
BigInt random_bits(Rng& rng, long bits) {
  const long words = (bits + 63) / 64;
  std::vector<unsigned char> bytes(static_cast<std::size_t>(words) * 8);
  for (long w = 0; w < words; ++w) {
    const std::uint64_t word = rng();
    for (int i = 0; i < 8; ++i)
      bytes[static_cast<std::size_t>(w * 8 + i)] = static_cast<unsigned char>(word >> (8 * i));
  }
  BigInt result = NTL::ZZFromBytes(bytes.data(), static_cast<long>(bytes.size()));
  NTL::trunc(result, result, bits);
  return result;
}
}  // namespace

BigInt random_below(Rng& rng, const BigInt& n) {
  if (NTL::sign(n) <= 0) {
    throw std::invalid_argument(
        fmt::format("random_below: bound {} must be positive", to_string(n)));
  }
  const long bits = NTL::NumBits(n);
  while (true) {
    BigInt candidate = random_bits(rng, bits);
    if (candidate < n) return candidate;
  }
}

BigInt random_bits_exact(Rng& rng, long bits) {
  if (bits < 1) {
    throw std::invalid_argument(fmt::format("random_bits_exact: bits {} must be at least 1", bits));
  }
  BigInt result = random_bits(rng, bits);
  NTL::SetBit(result, bits - 1);
  return result;
}

}  // namespace pqrl::dlp
