#pragma once
// Number options for CLI11, parsed strictly: the whole text in decimal (no hex, no octal
// "010", no trailing garbage, nothing out of range), so that a bad value fails the parse
// with a message naming the flag ("--at: expects a positive number, got \"abc\"").
#include <CLI/CLI.hpp>

#include <charconv>
#include <concepts>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace rimu::cli {

/// What a real-number option accepts: a finite number in [min, max] (above min, not at it,
/// when `above_min`), and the words the error uses for it.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool above_min = false;
  const char* words = "a number";
};
inline constexpr NumberRange positive{0.0, std::numeric_limits<double>::infinity(), true, "a positive number"};
inline constexpr NumberRange non_negative{0.0, std::numeric_limits<double>::infinity(), false, "a number >= 0"};

/// The whole of `text` as a finite decimal number, or nullopt.
std::optional<double> to_number(std::string_view text);

/// Adds the real-number option `name`; its value goes to `target`. Type name "X".
CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, const NumberRange& range,
                        const std::string& help);
CLI::Option* add_number(CLI::App& app, const std::string& name, std::optional<double>& target,
                        const NumberRange& range, const std::string& help);

/// The whole of `text` as a decimal integer of type T, or nullopt.
template <std::integral T>
std::optional<T> to_integer(std::string_view text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// "an integer from 2 to 16", "an integer >= 1".
std::string integer_words(long long min, unsigned long long max, bool max_is_type_max);

/// Adds the integer option `name` (decimal, in [min, max]); its value goes to `target`.
/// Type name "N".
template <std::integral T, typename Target>
CLI::Option* add_integer(CLI::App& app, const std::string& name, Target& target, T min, T max,
                         const std::string& help) {
  const std::string words = integer_words(static_cast<long long>(min), static_cast<unsigned long long>(max),
                                          max == std::numeric_limits<T>::max());
  auto check = [min, max, words](std::string& text) -> std::string {
    const std::optional<T> v = to_integer<T>(text);
    if (v && *v >= min && *v <= max) return {};
    return "expects " + words + ", got \"" + text + "\"";
  };
  auto store = [&target](const std::string& text) { target = *to_integer<T>(text); };
  return app.add_option_function<std::string>(name, store, help)->check(CLI::Validator(check, ""))->type_name("N");
}

}  // namespace rimu::cli
