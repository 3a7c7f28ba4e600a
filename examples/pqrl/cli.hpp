#pragma once
/// \file
/// Shared pieces of the pqrl command line. Conventions every command follows:
/// plain output prints only the value, on one line, so scripts can use it;
/// `--json` prints one JSON object; bad input ends with exit code 2 and one line
/// on stderr naming the bad value (std::invalid_argument, std::domain_error,
/// std::out_of_range and UsageError all mean bad input).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace pqrl::cli {

/// "[min, max]" of an integer type, for messages.
template <typename T>
std::string fmt_range() {
  return "[" + std::to_string(std::numeric_limits<T>::min()) + ", " +
         std::to_string(std::numeric_limits<T>::max()) + "]";
}

/// Bad command-line input detected by a command itself.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A command that ran on valid input but could not produce its result (training
/// diverged, a budget ran out): main() prints the message as the one stderr line and
/// exits with code 3.
class RunFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Prints `value` as one compact JSON line on stdout.
void print_json(const nlohmann::json& value);

namespace detail {
template <typename T>
struct integer_of {
  using type = T;
};
template <typename T>
struct integer_of<std::optional<T>> {
  using type = T;
};
template <typename T>
struct integer_of<std::vector<T>> {
  using type = T;
};
}  // namespace detail

/// Decimal integers of type T, the one reading of every integer flag: digits with an
/// optional sign, leading zeros read as decimal ("0100" is 100; CLI11 alone would read
/// octal), anything outside T's range refused naming the value as given.
template <typename T>
CLI::Validator decimal() {
  static_assert(std::is_integral_v<T>);
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string range = fmt_range<T>();
        std::string digits = text;
        if (!digits.empty() && digits.front() == '+') digits.erase(0, 1);
        T value{};
        const auto* end = digits.data() + digits.size();
        const auto [ptr, ec] = std::from_chars(digits.data(), end, value, 10);
        if (digits.empty() || ptr != end || ec != std::errc()) {
          return "'" + text + "' is not a decimal integer in " + range;
        }
        text = std::to_string(value);  // canonical form for CLI11's own conversion
        return {};
      },
      "", "decimal");
}

/// A value as the user gave it, for a message: a number of up to 48 digits (other text:
/// 256 characters) unchanged, else its first 40 characters and the length (10,000
/// digits become "<first 40 digits>… (10000 digits)"), so a pasted 10,000-digit --p
/// does not fill the terminal.
std::string shown_value(std::string_view text);

/// The one line main() prints for an error: every run of digits, and every word, longer
/// than shown_value() keeps is cut by it; line breaks become spaces.
std::string error_line(std::string_view message);

/// Refuses an integer outside [low, high], naming the value as given and the bound
/// ("300 outside [1, 256]"); `why` says where the bound comes from, for --help.
CLI::Validator bounded(long long low, long long high, const std::string& why = "");

/// A number (int, double), rejecting text that is not one and, unless
/// `allow_non_finite`, nan and inf.
CLI::Validator finite_number(bool allow_non_finite = false);

/// Throws UsageError "<what>[i] = <value> is not finite" for the first non-finite entry
/// (lists accept nan and inf as numbers so that the message can name the position).
void require_finite(const std::vector<double>& values, const std::string& what);

/// Adds an integer option (T, std::optional<T> or std::vector<T>, lists comma-separated)
/// read by decimal<T>().
template <typename Target>
CLI::Option* add_integer(CLI::App* app, const std::string& name, Target& target,
                         const std::string& description) {
  using T = typename detail::integer_of<Target>::type;
  auto* option = app->add_option(name, target, description)->transform(decimal<T>());
  if constexpr (!std::is_same_v<Target, T> && !std::is_same_v<Target, std::optional<T>>)
    option->delimiter(',');
  return option;
}

/// Adds a floating-point option (double, std::optional<double> or std::vector<double>,
/// lists comma-separated), refusing text that is not a finite number (lists: see
/// require_finite).
template <typename Target>
CLI::Option* add_number(CLI::App* app, const std::string& name, Target& target,
                        const std::string& description) {
  constexpr bool list = std::is_same_v<Target, std::vector<double>>;
  auto* option = app->add_option(name, target, description)->check(finite_number(list));
  if constexpr (list) option->delimiter(',');
  return option;
}

/// "cannot read <what> '<path>'" (what: "checkpoint", "model file", …), or for a file
/// given by a flag (what = "--model") "--model: cannot read '<path>'".
std::string cannot_read(const std::filesystem::path& path, const std::string& what);

/// Reads and parses a JSON file with the library's parser and limits
/// (pqrl::parse_json_text: size, nesting depth); throws UsageError
/// "cannot_read(path, what): …" (no such file, not a regular file, not valid JSON (line
/// L, column C): REASON, larger than the limit …, nests … deeper than the limit …).
nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what);

/// Runs `read` (which interprets the JSON of `path`); a bad-input exception becomes a
/// UsageError "cannot_read(path, what): <message>".
template <typename F>
auto interpret_file(const std::filesystem::path& path, const std::string& what, F&& read) {
  try {
    return read();
  } catch (const nlohmann::json::exception&) {
    throw UsageError(cannot_read(path, what) + ": unexpected structure or field types");
  } catch (const std::invalid_argument& e) {
    throw UsageError(cannot_read(path, what) + ": " + e.what());
  } catch (const std::out_of_range& e) {
    throw UsageError(cannot_read(path, what) + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw UsageError(cannot_read(path, what) + ": " + e.what());
  }
}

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
