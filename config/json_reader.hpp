#pragma once
// Reading config files: JSON with // comments, type-checked keys with JSON-pointer errors,
// unknown-key detection and dotted-path overrides (--set). Shared by every config loader.
//
//   nlohmann::json doc = parse_json_with_comments(text, "rimud.json");
//   ObjectReader rm(doc, "");                 // the whole document
//   rm.read_object("rm", [&](ObjectReader& r) {
//     r.read_enum("mode", opts.mode, {{"paper", RmMode::paper}, …});
//     r.read_integer("points", opts.points, 1, 4);
//   });                                       // unknown keys inside "rm" are reported here
//   rm.finish();                              // … and at the top level here
//
// Errors are ConfigError: `/reed/gpio/line: expected unsigned integer, got "7"`.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/expected.hpp"

namespace rimu::config {

/// A config that cannot be used, thrown by the readers: the project's Error (core/expected.hpp)
/// — its kind (a file that cannot be read, bad JSON, a bad value), where (`pointer`, e.g.
/// "/reed/gpio/line"; "" for the document itself) and what (`message`, e.g. `expected
/// unsigned integer, got "7"`) — with what() "<pointer>: <message>".
struct ConfigError : std::runtime_error, Error {
  ConfigError(std::string pointer, std::string message, ErrorKind kind = ErrorKind::invalid);
  explicit ConfigError(Error e);
};

/// Parses JSON that may contain // (and /* */) comments outside strings. A syntax error is a
/// ConfigError with an empty pointer and the message `<source>:<line>:<column>: <reason>`.
nlohmann::json parse_json_with_comments(std::string_view text, std::string_view source);

/// The whole file, or nullopt when it cannot be opened or read.
std::optional<std::string> read_text_file(const std::string& path);

/// `base` + "/" + key, with the key escaped as RFC 6901 says (~ → ~0, / → ~1).
std::string pointer_append(std::string_view base, std::string_view key);

/// A short rendering of a value for messages: `"7"`, `1.5`, `[1,2]` (cut when long).
std::string describe(const nlohmann::json& value);

/// Applies one `--set` override: KEY=VALUE with KEY a dotted path ("platform.rate_dps";
/// a segment that is a number indexes an existing array). VALUE is parsed as JSON when it
/// parses (100, true, [1,2], {"a":1}), else taken as a string (float64). Missing objects on
/// the way are created.
/// Nothing when applied; else the Error: kind syntax when the text is not KEY=VALUE or the
/// key is malformed (a command-line mistake, pointer ""), kind invalid with the pointer
/// where the path runs through a value that is not an object, or past an array's end.
Expected<void> apply_set(nlohmann::json& doc, std::string_view key_eq_value);

/// Bounds of a number; exclusive ends print as ( or ).
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static NumberRange any() { return {}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (0, max]
  static NumberRange positive(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, true, false};
  }
  /// [0, max]
  static NumberRange non_negative(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, false, false};
  }
  bool contains(double v) const;
  std::string to_string() const;  ///< "[0, 1]", "(0, inf)"
};

/**
 * @brief Reads the keys of one JSON object, each type-checked, and reports unknown keys.
 *
 * Every read_* leaves `out` untouched when the key is absent (the default stays) and throws
 * ConfigError naming the key's pointer when the value has the wrong type or range. finish()
 * throws for keys that no read_* asked for.
 */
class ObjectReader {
 public:
  /// `value` must be an object, else ConfigError at `pointer`. `pointer` is the object's
  /// JSON pointer ("" for the document).
  ObjectReader(const nlohmann::json& value, std::string pointer);

  const std::string& pointer() const { return pointer_; }
  std::string pointer_of(std::string_view key) const { return pointer_append(pointer_, key); }
  /// Whether the key is present (and marks it known).
  bool has(std::string_view key);
  /// The raw value or nullptr (marks the key known).
  const nlohmann::json* get(std::string_view key);

  void read(std::string_view key, bool& out);
  void read(std::string_view key, std::string& out);
  void read_number(std::string_view key, double& out, NumberRange range = {});

  /// An integer (a float with an integral value is accepted) within [min, max].
  template <std::signed_integral T>
  void read_integer(std::string_view key, T& out, T min = std::numeric_limits<T>::lowest(),
                    T max = std::numeric_limits<T>::max()) {
    if (const nlohmann::json* v = get(key)) {
      out = static_cast<T>(integer_value(*v, pointer_of(key), static_cast<std::int64_t>(min),
                                         static_cast<std::int64_t>(max)));
    }
  }

  /// A non-negative integer up to max.
  template <std::unsigned_integral T>
  void read_unsigned(std::string_view key, T& out, T max = std::numeric_limits<T>::max()) {
    if (const nlohmann::json* v = get(key)) {
      out = static_cast<T>(unsigned_value(*v, pointer_of(key), static_cast<std::uint64_t>(max)));
    }
  }

  /// A string that must be one of `allowed` (name, value).
  template <class E>
  void read_enum(std::string_view key, E& out,
                 std::initializer_list<std::pair<std::string_view, E>> allowed) {
    const nlohmann::json* v = get(key);
    if (!v) return;
    std::vector<std::string_view> names;
    for (const auto& a : allowed) names.push_back(a.first);
    const std::size_t i = enum_index(*v, pointer_of(key), names);
    out = (allowed.begin() + i)->second;
  }

  /// An array of numbers with min_len ≤ size ≤ max_len, each in `range`.
  void read_numbers(std::string_view key, std::vector<double>& out, std::size_t min_len,
                    std::size_t max_len, NumberRange range = {});

  /// Exactly N numbers; with `broadcast`, a single number sets all N.
  template <std::size_t N>
  void read_numbers(std::string_view key, std::array<double, N>& out, NumberRange range = {},
                    bool broadcast = false) {
    const nlohmann::json* v = get(key);
    if (!v) return;
    const std::string p = pointer_of(key);
    if (broadcast && v->is_number()) {
      const double x = number_value(*v, p, range);
      out.fill(x);
      return;
    }
    std::vector<double> tmp;
    numbers_value(*v, p, N, N, range, tmp, broadcast);
    for (std::size_t i = 0; i < N; ++i) out[i] = tmp[i];
  }

  /// An array of strings.
  void read_strings(std::string_view key, std::vector<std::string>& out);

  /// A nested object, read by `fn(ObjectReader&)` and then checked for unknown keys.
  /// When the key is absent, fn still runs on an empty object (defaults stay).
  void read_object(std::string_view key, const std::function<void(ObjectReader&)>& fn);

  /// An array of objects replacing `out` when present: each element is default-constructed,
  /// read by `fn(ObjectReader&, T&)` and checked for unknown keys.
  template <class T, class Fn>
  void read_list(std::string_view key, std::vector<T>& out, Fn&& fn) {
    const nlohmann::json* v = get(key);
    if (!v) return;
    const std::string p = pointer_of(key);
    if (!v->is_array()) throw_type(p, "array", *v);
    std::vector<T> result;
    for (std::size_t i = 0; i < v->size(); ++i) {
      ObjectReader r((*v)[i], pointer_append(p, std::to_string(i)));
      T item{};
      fn(r, item);
      r.finish();
      result.push_back(std::move(item));
    }
    out = std::move(result);
  }

  /// Throws for the first key no read_* asked for, listing the known ones.
  void finish() const;

  [[noreturn]] static void throw_type(const std::string& pointer, std::string_view expected,
                                      const nlohmann::json& got);

 private:
  static double number_value(const nlohmann::json& v, const std::string& p, const NumberRange& r);
  static std::int64_t integer_value(const nlohmann::json& v, const std::string& p, std::int64_t min,
                                    std::int64_t max);
  static std::uint64_t unsigned_value(const nlohmann::json& v, const std::string& p, std::uint64_t max);
  static std::size_t enum_index(const nlohmann::json& v, const std::string& p,
                                const std::vector<std::string_view>& names);
  static void numbers_value(const nlohmann::json& v, const std::string& p, std::size_t min_len,
                            std::size_t max_len, const NumberRange& r, std::vector<double>& out,
                            bool scalar_ok);

  const nlohmann::json& obj_;
  std::string pointer_;
  std::vector<std::string> known_;  ///< keys asked for, in order
};

}  // namespace rimu::config
