#include "examples/pqrl/cli.hpp"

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

namespace {
std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) items.push_back(item);
  if (!text.empty() && text.back() == ',') items.emplace_back();
  return items;
}
}  // namespace

std::vector<double> parse_double_list(const std::string& text, const std::string& what) {
  std::vector<double> values;
  for (const auto& item : split_commas(text)) {
    double value = 0.0;
    const auto* end = item.data() + item.size();
    auto [ptr, ec] = std::from_chars(item.data(), end, value);
    if (item.empty() || ec != std::errc() || ptr != end) {
      throw UsageError(fmt::format("{}: '{}' is not a number (in '{}')", what, item, text));
    }
    values.push_back(value);
  }
  if (values.empty()) throw UsageError(fmt::format("{}: empty list", what));
  return values;
}

std::vector<long long> parse_int_list(const std::string& text, const std::string& what) {
  std::vector<long long> values;
  for (const auto& item : split_commas(text)) {
    long long value = 0;
    const auto* end = item.data() + item.size();
    auto [ptr, ec] = std::from_chars(item.data(), end, value);
    if (item.empty() || ec != std::errc() || ptr != end) {
      throw UsageError(fmt::format("{}: '{}' is not an integer (in '{}')", what, item, text));
    }
    values.push_back(value);
  }
  if (values.empty()) throw UsageError(fmt::format("{}: empty list", what));
  return values;
}

}  // namespace pqrl::cli
