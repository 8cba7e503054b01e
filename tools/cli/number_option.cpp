#include "tools/cli/number_option.hpp"

#include <cmath>

namespace rimu::cli {
namespace {

bool in_range(double x, const NumberRange& r) {
  return (r.above_min ? x > r.min : x >= r.min) && x <= r.max;
}

/// The check CLI11 runs on the text before the value is stored.
CLI::Validator number_check(const NumberRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const std::optional<double> x = to_number(text);
        if (x && in_range(*x, range)) return {};
        return std::string("expects ") + range.words + ", got \"" + text + "\"";
      },
      "");
}

template <typename Target>
CLI::Option* add_number_to(CLI::App& app, const std::string& name, Target& target, const NumberRange& range,
                           const std::string& help) {
  auto store = [&target](const std::string& text) { target = *to_number(text); };
  return app.add_option_function<std::string>(name, store, help)->check(number_check(range))->type_name("X");
}

}  // namespace

std::optional<double> to_number(std::string_view text) {
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

CLI::Option* add_number(CLI::App& app, const std::string& name, double& target, const NumberRange& range,
                        const std::string& help) {
  return add_number_to(app, name, target, range, help);
}

CLI::Option* add_number(CLI::App& app, const std::string& name, std::optional<double>& target,
                        const NumberRange& range, const std::string& help) {
  return add_number_to(app, name, target, range, help);
}

std::string integer_words(long long min, unsigned long long max, bool max_is_type_max) {
  if (max_is_type_max) return "an integer >= " + std::to_string(min);
  return "an integer from " + std::to_string(min) + " to " + std::to_string(max);
}

}  // namespace rimu::cli
