#include "examples/pqrl/cli.hpp"

#include "pqrl/core/atomic_file.hpp"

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
  if (!std::filesystem::exists(path, ec)) throw UsageError(where + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw UsageError(where + ": it is a directory");
  std::string text;
  try {
    text = pqrl::read_file(path);
  } catch (const std::exception&) {
    throw UsageError(where + ": not readable");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line and column of the byte where parsing failed (1-based).
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    if (text.empty()) throw UsageError(where + ": the file is empty");
    throw UsageError(fmt::format("{}: not valid JSON (line {}, column {})", where, line, column));
  }
}

}  // namespace pqrl::cli
