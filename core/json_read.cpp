#include "pqrl/core/json_read.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace pqrl {

namespace {

// Thrown by the parser callback when the nesting limit is crossed.
struct TooDeep {};

// Line and column (1-based) of byte `offset` of `text`.
std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// The reason of a nlohmann parse error in plain words: its text after " - " (e.g.
// "unexpected end of input", "invalid literal"), without the exception id, the
// position (we compute our own) and the echo of the bytes read.
std::string plain_reason(const std::string& what) {
  std::string reason = what;
  if (reason.rfind("[json.exception", 0) == 0) {
    if (const auto id_end = reason.find("] "); id_end != std::string::npos)
      reason = reason.substr(id_end + 2);
  }
  if (const auto dash = reason.find(" - "); dash != std::string::npos) {
    reason = reason.substr(dash + 3);
  } else if (const auto colon = reason.find(": "); colon != std::string::npos) {
    reason = reason.substr(colon + 2);
  }
  if (const auto last = reason.find("; last read"); last != std::string::npos) reason.resize(last);
  std::string out;
  for (const char c : reason) {
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return out.empty() ? "syntax error" : out;
}

}  // namespace

std::string json_file_source(const std::filesystem::path& path, std::string_view what) {
  return fmt::format("{} '{}'", what, path.string());
}

nlohmann::json parse_json_text(std::string_view text, std::string_view source,
                               const JsonLimits& limits) {
  const auto refuse = [&](std::string reason, std::size_t line = 0, std::size_t column = 0) {
    throw JsonParseError(fmt::format("{} is {}", source, reason), reason, line, column);
  };
  if (text.size() > limits.max_bytes) {
    refuse(fmt::format("larger than the limit of {} bytes", limits.max_bytes));
  }
  const int max_depth = limits.max_depth;
  // The callback sees the depth of the enclosing containers at each opening bracket.
  const nlohmann::json::parser_callback_t callback =
      [max_depth](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
        if ((event == nlohmann::json::parse_event_t::object_start ||
             event == nlohmann::json::parse_event_t::array_start) &&
            depth >= max_depth) {
          throw TooDeep{};
        }
        return true;
      };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), callback);
  } catch (const TooDeep&) {
    const std::string reason =
        fmt::format("nests arrays or objects deeper than the limit of {} levels", max_depth);
    throw JsonParseError(fmt::format("{} {}", source, reason), reason, 0, 0);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based count of bytes read when the error was found.
    const auto [line, column] = line_and_column(text, e.byte > 0 ? e.byte - 1 : 0);
    refuse(fmt::format("not valid JSON: {} at line {}, column {}", plain_reason(e.what()), line,
                       column),
           line, column);
  } catch (const nlohmann::json::exception& e) {
    // Number overflow (1e400) is the only other error the parser reports.
    refuse(fmt::format("not valid JSON: {}", plain_reason(e.what())));
  }
  return nullptr;  // not reached: every catch throws
}

nlohmann::json parse_json_file(const std::filesystem::path& path, std::string_view what,
                               const JsonLimits& limits) {
  const std::string source = json_file_source(path, what);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw std::runtime_error(fmt::format("cannot open {}: no such file", source));
  }
  // A FIFO or device would block or never end; only regular files are read.
  if (!std::filesystem::is_regular_file(status)) {
    throw std::runtime_error(fmt::format("cannot read {}: not a regular file", source));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format("cannot open {}: {}", source, std::strerror(errno)));
  }
  // Read at most one byte beyond the limit, so a file growing meanwhile is still refused.
  std::string text;
  char buffer[1 << 16];
  while (in && text.size() <= limits.max_bytes) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(fmt::format("cannot read {}", source));
  return parse_json_text(text, source, limits);
}

namespace detail {

std::string json_excerpt(const nlohmann::json& value) {
  // Depth-limited input keeps dump() safe; the replace handler keeps it from throwing.
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

void json_fail(std::string_view context, const std::string& message) {
  throw std::invalid_argument(fmt::format("{}: {}", context, message));
}

void json_wrong_type(std::string_view context, std::string_view path, std::string_view expected,
                     const nlohmann::json& value) {
  json_fail(context, fmt::format("field '{}' has the wrong type: expected {}, not {}", path,
                                 expected, json_excerpt(value)));
}

namespace {
[[noreturn]] void not_an_integer(std::string_view context, std::string_view path,
                                 const nlohmann::json& j, const std::string& range) {
  json_fail(context,
            fmt::format("field '{}' is not an integer in {}: {}", path, range, json_excerpt(j)));
}
}  // namespace

std::int64_t json_signed(const nlohmann::json& j, std::string_view context, std::string_view path,
                         std::int64_t low, std::int64_t high) {
  const std::string range = fmt::format("[{}, {}]", low, high);
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    if (high < 0 || u > static_cast<std::uint64_t>(high)) not_an_integer(context, path, j, range);
    return static_cast<std::int64_t>(u);
  }
  if (j.is_number_integer()) {
    const std::int64_t i = j.get<std::int64_t>();
    if (i < low || i > high) not_an_integer(context, path, j, range);
    return i;
  }
  if (j.is_number_float()) {
    const double d = j.get<double>();
    // ±2^63 bound the doubles that convert exactly; beyond, refuse before converting.
    if (!(std::trunc(d) == d) || !(d >= -9223372036854775808.0 && d < 9223372036854775808.0)) {
      not_an_integer(context, path, j, range);
    }
    const auto i = static_cast<std::int64_t>(d);
    if (i < low || i > high) not_an_integer(context, path, j, range);
    return i;
  }
  not_an_integer(context, path, j, range);
}

std::uint64_t json_unsigned(const nlohmann::json& j, std::string_view context,
                            std::string_view path, std::uint64_t high) {
  const std::string range = fmt::format("[0, {}]", high);
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    if (u > high) not_an_integer(context, path, j, range);
    return u;
  }
  if (j.is_number_integer()) {
    // Built in code (not parsed), a non-negative int is stored signed.
    const std::int64_t i = j.get<std::int64_t>();
    if (i < 0 || static_cast<std::uint64_t>(i) > high) not_an_integer(context, path, j, range);
    return static_cast<std::uint64_t>(i);
  }
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (!(std::trunc(d) == d) || !(d >= 0.0 && d < 18446744073709551616.0)) {
      not_an_integer(context, path, j, range);
    }
    const auto u = static_cast<std::uint64_t>(d);
    if (u > high) not_an_integer(context, path, j, range);
    return u;
  }
  not_an_integer(context, path, j, range);
}

double json_double(const nlohmann::json& j, std::string_view context, std::string_view path) {
  if (!j.is_number()) json_wrong_type(context, path, "a number", j);
  return j.get<double>();
}

}  // namespace detail

JsonFields::JsonFields(const nlohmann::json& json, std::string context, std::string path)
    : json_(json), context_(std::move(context)), path_(std::move(path)) {
  if (!json_.is_object()) {
    if (path_.empty()) {
      detail::json_fail(context_,
                        fmt::format("expected a JSON object, not {}", detail::json_excerpt(json_)));
    }
    detail::json_wrong_type(context_, path_, "an object", json_);
  }
}

std::string JsonFields::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

bool JsonFields::has(std::string_view key) {
  known_.emplace(key);
  return json_.contains(std::string(key));
}

void JsonFields::require(std::string_view key) {
  if (!has(key)) detail::json_fail(context_, fmt::format("missing field '{}'", path_of(key)));
}

const nlohmann::json* JsonFields::child(std::string_view key) {
  if (!has(key)) return nullptr;
  return &json_[std::string(key)];
}

const nlohmann::json& JsonFields::required_child(std::string_view key) {
  require(key);
  return json_[std::string(key)];
}

void JsonFields::finish() const {
  for (const auto& item : json_.items()) {
    if (!known_.count(item.key())) {
      detail::json_fail(context_, fmt::format("unknown field '{}'", path_of(item.key())));
    }
  }
}

void JsonFields::fail(std::string_view key, const std::string& why) const {
  detail::json_fail(context_, fmt::format("field '{}' {}", path_of(key), why));
}

}  // namespace pqrl
