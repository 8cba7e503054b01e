#include "tests/golden/compare/jsonl_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace rimu::golden {
namespace {

/// The kind of a JSON value as the comparison sees it: every number is a "number".
std::string kind(const nlohmann::json& j) {
  if (j.is_number()) return "number";
  if (j.is_string()) return "string";
  if (j.is_boolean()) return "bool";
  if (j.is_null()) return "null";
  if (j.is_array()) return "array";
  if (j.is_object()) return "object";
  return "binary";
}

/// A value for a message, cut so that a long array or object does not flood it.
std::string shown(const nlohmann::json& j) {
  std::string s = j.dump();
  constexpr std::size_t limit = 120;
  if (s.size() > limit) s = s.substr(0, limit) + "…";
  return s;
}

std::string shown(std::string_view line) {
  constexpr std::size_t limit = 120;
  if (line.size() > limit) return std::string(line.substr(0, limit)) + "…";
  return std::string(line);
}

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

/// Two integers (signed or unsigned as nlohmann parsed them) are the same value.
bool same_integer(const nlohmann::json& a, const nlohmann::json& b) {
  constexpr auto int_max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (a.is_number_unsigned() && b.is_number_unsigned()) return a.get<std::uint64_t>() == b.get<std::uint64_t>();
  if (a.is_number_unsigned() && a.get<std::uint64_t>() > int_max) return false;
  if (b.is_number_unsigned() && b.get<std::uint64_t>() > int_max) return false;
  return a.get<std::int64_t>() == b.get<std::int64_t>();
}

void compare_numbers(const nlohmann::json& expected, const nlohmann::json& actual, const std::string& path,
                     std::size_t line, const CompareOptions& options, std::vector<Difference>& out) {
  if (expected.is_number_integer() && actual.is_number_integer()) {
    if (!same_integer(expected, actual))
      out.push_back({line, path, "expected " + expected.dump() + ", got " + actual.dump() + " (integers agree exactly)"});
    return;
  }
  const double x = expected.get<double>(), y = actual.get<double>();
  const double diff = std::abs(x - y);
  const double scale = std::max(std::abs(x), std::abs(y));
  const Tolerance& t = options.tolerance;
  const double allowed = std::max(t.relative * scale, t.absolute);
  if (diff <= allowed) return;
  out.push_back({line, path,
                 "expected " + expected.dump() + ", got " + actual.dump() + " (difference " + format_number(diff) +
                     ", relative " + format_number(diff / scale) + ", allowed " + format_number(allowed) + ")"});
}

}  // namespace

std::string pointer_token(std::string_view key) {
  // nlohmann's own RFC 6901 escaping (~ → ~0, / → ~1), without the leading '/'
  return (nlohmann::json::json_pointer() / std::string(key)).to_string().substr(1);
}

void compare_json(const nlohmann::json& expected, const nlohmann::json& actual, const std::string& path,
                  std::size_t line, const CompareOptions& options, std::vector<Difference>& out) {
  const std::string ek = kind(expected), ak = kind(actual);
  if (ek != ak) {
    out.push_back({line, path, "expected " + ek + " " + shown(expected) + ", got " + ak + " " + shown(actual)});
    return;
  }
  if (expected.is_number()) {
    compare_numbers(expected, actual, path, line, options, out);
    return;
  }
  if (expected.is_object()) {
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      if (options.ignored_members.contains(it.key())) continue;
      const std::string p = path + "/" + pointer_token(it.key());
      const auto found = actual.find(it.key());
      if (found == actual.end()) {
        out.push_back({line, p, "missing member (expected " + shown(it.value()) + ")"});
        continue;
      }
      compare_json(it.value(), *found, p, line, options, out);
    }
    for (auto it = actual.begin(); it != actual.end(); ++it) {
      if (options.ignored_members.contains(it.key()) || expected.contains(it.key())) continue;
      out.push_back({line, path + "/" + pointer_token(it.key()), "extra member " + shown(it.value())});
    }
    return;
  }
  if (expected.is_array()) {
    if (expected.size() != actual.size()) {
      out.push_back({line, path,
                     "expected an array of " + std::to_string(expected.size()) + " elements, got " +
                         std::to_string(actual.size()) + ": " + shown(actual)});
      return;
    }
    for (std::size_t i = 0; i < expected.size(); ++i)
      compare_json(expected[i], actual[i], path + "/" + std::to_string(i), line, options, out);
    return;
  }
  if (expected != actual) out.push_back({line, path, "expected " + shown(expected) + ", got " + shown(actual)});
}

namespace {

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

Comparison compare_jsonl(std::string_view expected_text, std::string_view actual_text, const CompareOptions& options) {
  const std::vector<std::string_view> expected = split_lines(expected_text), actual = split_lines(actual_text);
  std::vector<Difference> all;
  const std::size_t common = std::min(expected.size(), actual.size());
  for (std::size_t i = 0; i < common; ++i) {
    const std::size_t line = i + 1;
    const nlohmann::json e = nlohmann::json::parse(expected[i], nullptr, false);
    const nlohmann::json a = nlohmann::json::parse(actual[i], nullptr, false);
    if (e.is_discarded()) all.push_back({line, "", "expected line is not JSON: " + shown(expected[i])});
    if (a.is_discarded()) all.push_back({line, "", "actual line is not JSON: " + shown(actual[i])});
    if (e.is_discarded() || a.is_discarded()) continue;
    compare_json(e, a, "", line, options, all);
  }
  if (expected.size() != actual.size()) {
    const bool extra = actual.size() > expected.size();
    const std::string_view first = extra ? actual[common] : expected[common];
    all.push_back({common + 1, "",
                   "expected " + std::to_string(expected.size()) + " lines, got " + std::to_string(actual.size()) +
                       (extra ? "; first extra line: " : "; first missing line: ") + shown(first)});
  }
  Comparison c;
  c.total = all.size();
  c.lines = common;
  if (options.max_differences != 0 && all.size() > options.max_differences) all.resize(options.max_differences);
  c.differences = std::move(all);
  return c;
}

std::string describe(const Difference& d, const std::string& file) {
  return file + ":" + std::to_string(d.line) + ": " + (d.path.empty() ? "(line)" : d.path) + ": " + d.what;
}

std::string describe(const Comparison& c, const std::string& file) {
  std::string s;
  for (const Difference& d : c.differences) s += describe(d, file) + "\n";
  if (c.total > c.differences.size())
    s += file + ": " + std::to_string(c.total) + " differences in all (" + std::to_string(c.differences.size()) +
         " shown)\n";
  return s;
}

}  // namespace rimu::golden
