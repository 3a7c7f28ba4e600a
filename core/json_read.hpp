#pragma once
/// \file
/// The one way pqrl reads JSON that a person or another program wrote (model, run,
/// trainer config, checkpoint, separation config, cell files): parse with limits on
/// size and nesting, then read each field with its type, integrality and range
/// checked, and refuse fields nobody asked for. Every message names the file (or
/// what was read) and the field path, in plain words: never a C++ name, never
/// nlohmann's "[json.exception…]" text, never a silently narrowed number.
///
/// Why a depth limit: nlohmann parses without recursion but prints and compares
/// recursively, so a 100,000-deep array parses and then overflows the stack when it
/// is written out again (and 30,000 levels make a 300 KB file a 900 MB results.json).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace pqrl {

/// What parse_json_text and parse_json_file accept at most.
struct JsonLimits {
  /// Bytes of text (256 MiB: a checkpoint of a million episodes is about 100 MB).
  std::size_t max_bytes = std::size_t{256} << 20;
  /// Nesting of arrays and objects (our files nest at most 6 levels).
  int max_depth = 64;
};

/// Why parse_json_text refused a text: its what() is the whole message
/// ("SOURCE is not valid JSON: …"); reason() is the part after the source, and line()
/// and column() the position of a syntax error (0 for a limit or a number overflow), so
/// that a caller (the command line) can word the message its own way.
class JsonParseError : public std::invalid_argument {
 public:
  /// `message` is what(); `reason` the plain reason; line/column 1-based or 0.
  JsonParseError(const std::string& message, std::string reason, std::size_t line,
                 std::size_t column)
      : std::invalid_argument(message), reason_(std::move(reason)), line_(line), column_(column) {}
  /// "not valid JSON: unexpected end of input", "larger than the limit of N bytes", …
  const std::string& reason() const noexcept { return reason_; }
  /// 1-based line of a syntax error, 0 otherwise.
  std::size_t line() const noexcept { return line_; }
  /// 1-based column of a syntax error, 0 otherwise.
  std::size_t column() const noexcept { return column_; }

 private:
  std::string reason_;
  std::size_t line_ = 0, column_ = 0;
};

/// Parses `text`; `source` names it in messages (e.g. "model 'm.json'"). Throws
/// JsonParseError (a std::invalid_argument) "SOURCE is not valid JSON: REASON at line L,
/// column C", or naming the size or depth limit that was exceeded.
nlohmann::json parse_json_text(std::string_view text, std::string_view source,
                               const JsonLimits& limits = {});

/// Reads and parses the regular file `path`; `what` says what it is ("model",
/// "checkpoint") and messages name it as "WHAT 'PATH'". Throws std::runtime_error when
/// the file is missing, unreadable or not a regular file (a FIFO is refused at once),
/// std::invalid_argument when it is larger than limits.max_bytes or not valid JSON.
nlohmann::json parse_json_file(const std::filesystem::path& path, std::string_view what,
                               const JsonLimits& limits = {});

/// "WHAT 'PATH'", the source name parse_json_file uses.
std::string json_file_source(const std::filesystem::path& path, std::string_view what);

namespace detail {
/// The value for a message: its JSON text, shortened to 40 characters.
std::string json_excerpt(const nlohmann::json& value);
[[noreturn]] void json_fail(std::string_view context, const std::string& message);
[[noreturn]] void json_wrong_type(std::string_view context, std::string_view path,
                                  std::string_view expected, const nlohmann::json& value);
/// Reads an integer in [low, high] (also an integral float such as 1e3), refusing
/// fractions, out-of-range values and non-numbers.
std::int64_t json_signed(const nlohmann::json& j, std::string_view context, std::string_view path,
                         std::int64_t low, std::int64_t high);
std::uint64_t json_unsigned(const nlohmann::json& j, std::string_view context,
                            std::string_view path, std::uint64_t high);
double json_double(const nlohmann::json& j, std::string_view context, std::string_view path);

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsStringMap : std::false_type {};
template <class T>
struct IsStringMap<std::map<std::string, T>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};
}  // namespace detail

/// `j` as a T, checked: bool, std::string, any integer type (range of the type,
/// integrality), double (any JSON number; never NaN), Eigen::VectorXd and
/// std::vector/std::array/std::map<std::string, ·> of those. Throws
/// std::invalid_argument "CONTEXT: field 'PATH' …" naming what was expected.
template <class T>
T read_json_value(const nlohmann::json& j, std::string_view context, std::string_view path) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) detail::json_wrong_type(context, path, "true or false", j);
    return j.get<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) detail::json_wrong_type(context, path, "a string", j);
    return j.get<std::string>();
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    return static_cast<T>(detail::json_signed(j, context, path, std::numeric_limits<T>::min(),
                                              std::numeric_limits<T>::max()));
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(detail::json_unsigned(j, context, path, std::numeric_limits<T>::max()));
  } else if constexpr (std::is_same_v<T, double>) {
    return detail::json_double(j, context, path);
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    const auto values = read_json_value<std::vector<double>>(j, context, path);
    Eigen::VectorXd out(static_cast<Eigen::Index>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) out[static_cast<Eigen::Index>(i)] = values[i];
    return out;
  } else if constexpr (detail::IsVector<T>::value) {
    if (!j.is_array()) detail::json_wrong_type(context, path, "an array", j);
    T out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      out.push_back(read_json_value<typename T::value_type>(
          j[i], context, std::string(path) + "[" + std::to_string(i) + "]"));
    }
    return out;
  } else if constexpr (detail::IsArray<T>::value) {
    if (!j.is_array() || j.size() != std::tuple_size_v<T>) {
      detail::json_wrong_type(
          context, path, "an array of " + std::to_string(std::tuple_size_v<T>) + " entries", j);
    }
    T out;
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = read_json_value<typename T::value_type>(
          j[i], context, std::string(path) + "[" + std::to_string(i) + "]");
    }
    return out;
  } else if constexpr (detail::IsStringMap<T>::value) {
    if (!j.is_object()) detail::json_wrong_type(context, path, "an object", j);
    T out;
    for (const auto& item : j.items()) {
      out[item.key()] = read_json_value<typename T::mapped_type>(
          item.value(), context, path.empty() ? item.key() : std::string(path) + "." + item.key());
    }
    return out;
  } else {
    static_assert(!sizeof(T), "read_json_value: unsupported type");
  }
}

/// Reads the fields of one JSON object: each read checks its value (read_json_value),
/// and finish() refuses any field that was not read or asked about, so a typo never
/// silently changes a run. Messages are "CONTEXT: field 'PATH' …", PATH the dotted
/// path from the file's top ("sl.gamma", "observables[0][1].z").
class JsonFields {
 public:
  /// Throws std::invalid_argument when `json` is not an object. `path` is the
  /// object's own field path ("" at the top of the file).
  JsonFields(const nlohmann::json& json, std::string context, std::string path = "");

  /// Whether `key` is present; marks it as known.
  bool has(std::string_view key);
  /// Reads `key` into `value` when present (left unchanged otherwise); returns whether present.
  template <class T>
  bool read(std::string_view key, T& value) {
    if (!has(key)) return false;
    value = read_json_value<T>(json_[std::string(key)], context_, path_of(key));
    return true;
  }
  /// Like read(), and refuses a value outside [low, high] (integers and doubles).
  template <class T>
  bool read(std::string_view key, T& value, std::type_identity_t<T> low,
            std::type_identity_t<T> high) {
    T v = value;
    if (!read(key, v)) return false;
    if (!(v >= low && v <= high)) {
      fail(key, "= " + detail::json_excerpt(json_[std::string(key)]) + " is outside [" +
                    number_text(low) + ", " + number_text(high) + "]");
    }
    value = v;
    return true;
  }
  /// The value of `key`, which must be present ("missing field 'PATH'" otherwise).
  template <class T>
  T required(std::string_view key) {
    require(key);
    return read_json_value<T>(json_[std::string(key)], context_, path_of(key));
  }
  /// Like required(), and refuses a value outside [low, high].
  template <class T>
  T required(std::string_view key, std::type_identity_t<T> low, std::type_identity_t<T> high) {
    require(key);
    T v{};
    read(key, v, low, high);
    return v;
  }
  /// The raw JSON of a present field (for nested readers), or nullptr; marks it known.
  const nlohmann::json* child(std::string_view key);
  /// The raw JSON of a field that must be present.
  const nlohmann::json& required_child(std::string_view key);
  /// Refuses every field that was not read or asked about ("unknown field 'PATH'").
  void finish() const;

  /// "PATH.key" (or "key" at the top).
  std::string path_of(std::string_view key) const;
  /// The context of the messages.
  const std::string& context() const { return context_; }
  /// Throws std::invalid_argument "CONTEXT: field 'PATH.key' WHY".
  [[noreturn]] void fail(std::string_view key, const std::string& why) const;

 private:
  void require(std::string_view key);
  template <class T>
  static std::string number_text(T x) {
    if constexpr (std::is_floating_point_v<T>) {
      return nlohmann::json(x).dump();
    } else {
      return std::to_string(x);
    }
  }

  const nlohmann::json& json_;
  std::string context_;
  std::string path_;
  std::set<std::string, std::less<>> known_;
};

/// Runs `body` (a checker that does not know the file, e.g. validate()); its
/// std::invalid_argument "NAME: WHY" becomes "CONTEXT: WHY", so the message names the
/// file. Messages that already start with "CONTEXT: " pass unchanged.
template <class Body>
auto with_json_context(const std::string& context, Body body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind(context + ": ", 0) == 0) throw;
    const auto colon = what.find(": ");
    throw std::invalid_argument(context + ": " +
                                (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
}

}  // namespace pqrl
