#pragma once
/// \file
/// Shared pieces of the pqrl command line. Conventions every command follows:
/// plain output prints only the value, on one line, so scripts can use it;
/// `--json` prints one JSON object; bad input ends with exit code 2 and one line
/// on stderr naming the bad value (std::invalid_argument, std::domain_error,
/// std::out_of_range and UsageError all mean bad input).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pqrl::cli {

/// Bad command-line input detected by a command itself.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Prints `value` as one compact JSON line on stdout.
void print_json(const nlohmann::json& value);

/// Parses "a,b,c" into doubles; throws UsageError naming `what` and the bad item.
std::vector<double> parse_double_list(const std::string& text, const std::string& what);

/// Parses "a,b,c" into integers; throws UsageError naming `what` and the bad item.
std::vector<long long> parse_int_list(const std::string& text, const std::string& what);

/// Adds one group of subcommands to the application.
using CommandGroup = void (*)(CLI::App& app);

/// Registers a command group. Each <group>_commands.cpp holds one namespace-scope
///   const CommandRegistration registration{order, add_group};
/// so command groups can be added without editing main.cpp; `order` fixes the
/// order in --help (dlp 10, pqc 20, env 30, train 40, qsvm/theorem2 50, separation 60).
struct CommandRegistration {
  CommandRegistration(int order, CommandGroup add);
};

/// Every registered group, sorted by order (then by registration).
std::vector<CommandGroup> registered_command_groups();

}  // namespace pqrl::cli
