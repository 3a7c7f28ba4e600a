#include "examples/pqrl/cli.hpp"

#include "pqrl/core/atomic_file.hpp"
#include "pqrl/core/json_read.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace pqrl::cli {

namespace {
// Filled during static initialisation of the command files, read once by main().
std::vector<std::pair<int, CommandGroup>>& command_table() {
  static std::vector<std::pair<int, CommandGroup>> table;
  return table;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, CommandGroup add) {
  command_table().emplace_back(order, add);
}

std::vector<CommandGroup> registered_command_groups() {
  auto table = command_table();
  std::stable_sort(table.begin(), table.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CommandGroup> groups;
  for (const auto& entry : table) groups.push_back(entry.second);
  return groups;
}

void print_json(const nlohmann::json& value) { std::cout << value.dump() << '\n'; }

std::string shown_value(std::string_view text) {
  // Numbers are cut from 49 digits (no seed or count has more than 20; only the big
  // integers of the dlp commands do); other text (paths, names) only from 257
  // characters, so that real file names always appear in full.
  constexpr std::size_t head = 40;
  const bool number = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+';
  });
  const std::size_t keep_whole = number ? 48 : 256;
  if (text.size() <= keep_whole) return std::string(text);
  return fmt::format("{}… ({} {})", text.substr(0, head), text.size(),
                     number ? "digits" : "characters");
}

std::string error_line(std::string_view message) {
  std::string line;
  std::size_t i = 0;
  while (i < message.size()) {
    const auto is_word = [&](std::size_t k) {
      const char c = message[k];
      return c != ' ' && c != '\n' && c != '\r' && c != '\'' && c != '"';
    };
    if (!is_word(i)) {
      line += message[i] == '\n' || message[i] == '\r' ? ' ' : message[i];
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < message.size() && is_word(j)) ++j;
    std::string_view word = message.substr(i, j - i);
    // Keep trailing punctuation (", p = …,") outside the cut.
    std::size_t body = word.size();
    while (body > 0 && (word[body - 1] == ',' || word[body - 1] == ')' || word[body - 1] == ':' ||
                        word[body - 1] == ';'))
      --body;
    line += shown_value(word.substr(0, body));
    line += word.substr(body);
    i = j;
  }
  return line;
}

CLI::Validator bounded(long long low, long long high, const std::string& why) {
  return CLI::Validator(
      [low, high, why](std::string& text) -> std::string {
        long long value = 0;
        const auto* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (ptr != end || ec != std::errc() || value < low || value > high) {
          return fmt::format("{} outside [{}, {}]{}", shown_value(text), low, high,
                             why.empty() ? "" : " (" + why + ")");
        }
        return {};
      },
      fmt::format("in [{}, {}]", low, high), "bounded");
}

CLI::Validator finite_number(bool allow_non_finite) {
  return CLI::Validator(
      [allow_non_finite](std::string& text) -> std::string {
        double value = 0.0;
        const auto* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ptr != end || ec != std::errc())
          return "'" + text + "' is not a number";
        if (!allow_non_finite && !std::isfinite(value))
          return "'" + text + "' is not a finite number";
        return {};
      },
      "", "finite");
}

std::string cannot_read(const std::filesystem::path& path, const std::string& what) {
  if (what.rfind("--", 0) == 0) return fmt::format("{}: cannot read '{}'", what, path.string());
  return fmt::format("cannot read {} '{}'", what, path.string());
}

void require_finite(const std::vector<double>& values, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw UsageError(fmt::format("{}[{}] = {} is not finite", what, i, values[i]));
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what) {
  const std::string where = cannot_read(path, what);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw UsageError(where + ": no such file");
  if (std::filesystem::is_directory(status)) throw UsageError(where + ": it is a directory");
  // A FIFO or device would block or never end (pqrl::read_file refuses them too).
  if (!std::filesystem::is_regular_file(status)) throw UsageError(where + ": not a regular file");
  // The library's limits (core/json_read.hpp), checked before anything is read.
  const JsonLimits limits;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > limits.max_bytes) {
    throw UsageError(fmt::format("{}: larger than the limit of {} bytes", where, limits.max_bytes));
  }
  std::string text;
  try {
    text = pqrl::read_file(path);
  } catch (const std::exception&) {
    throw UsageError(where + ": not readable");
  }
  if (text.empty()) throw UsageError(where + ": the file is empty");
  try {
    return pqrl::parse_json_text(text, where, limits);
  } catch (const JsonParseError& e) {
    if (e.line() > 0) {
      std::string reason = e.reason();
      if (const auto at = reason.rfind(" at line "); at != std::string::npos) reason.resize(at);
      if (reason.rfind("not valid JSON: ", 0) == 0) reason.erase(0, 16);
      throw UsageError(fmt::format("{}: not valid JSON (line {}, column {}): {}", where, e.line(),
                                   e.column(), reason));
    }
    throw UsageError(fmt::format("{}: {}", where, e.reason()));
  }
}

}  // namespace pqrl::cli
