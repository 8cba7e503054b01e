#pragma once
// Golden-file comparison (INTERFACES.md "Golden files"): two JSON-lines texts compared line
// by line as JSON. Numbers agree within a relative tolerance (1e-9) with an absolute floor
// for values at or near zero; integers on both sides (counters, offsets, seq) agree exactly;
// members named `host_time` are left out at any depth; key order is not compared. Anything
// else is a difference naming the file, the line and the JSON pointer of the value: a
// differing line count, a line that is not JSON, a missing or extra member, an array of
// another length, a change of type (number, string, bool, null, array, object) or value.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace rimu::golden {

/// How close two numbers must be: |a − b| ≤ max(relative · max(|a|, |b|), absolute).
/// `absolute` is the floor for values at or near zero, where a relative bound alone would ask
/// for bit-identical round-off: a value that is zero in exact arithmetic comes out as the
/// round-off of the terms it is computed from, O(1)–O(10) in SI units, whose ulp is
/// 2e-16–2e-15. The smallest non-zero values in the golden outputs are ~1e-7 (rate of turn in
/// rad/s, coupling coefficients); the floor lets them move by 1e-8 relative, still far below
/// what a float32 sample resolves (6e-8 relative).
struct Tolerance {
  double relative = 1e-9;
  double absolute = 1e-15;
};

struct CompareOptions {
  Tolerance tolerance;
  std::set<std::string> ignored_members = {"host_time"};
  /// Differences listed at most (the count of all is still reported); 0 = no limit.
  std::size_t max_differences = 20;
};

/// One place where the actual text departs from the expected one.
struct Difference {
  std::size_t line = 0;  ///< 1-based line number (in both files: lines pair up by number)
  std::string path;      ///< JSON pointer of the value ("" = the whole line)
  std::string what;      ///< "expected 1.5, got 1.50001 (relative 6.7e-06)", "missing member", …
};

/// The result of comparing two texts.
struct Comparison {
  std::vector<Difference> differences;  ///< the first options.max_differences of them
  std::size_t total = 0;                ///< all differences found
  std::size_t lines = 0;                ///< lines compared (the shorter file's count)

  bool same() const { return total == 0; }
};

/// Differences between two JSON values; `path` is the pointer of `expected` in its line.
/// Appends to `out` (unbounded): compare_jsonl applies the limit.
void compare_json(const nlohmann::json& expected, const nlohmann::json& actual, const std::string& path,
                  std::size_t line, const CompareOptions& options, std::vector<Difference>& out);

/// Compares two JSON-lines texts. A trailing newline does not make an extra line; any other
/// empty line is a line that is not JSON.
Comparison compare_jsonl(std::string_view expected_text, std::string_view actual_text,
                         const CompareOptions& options = {});

/// "FILE:LINE: /path: what" — one difference as a reader wants it.
std::string describe(const Difference& d, const std::string& file);

/// Every listed difference of `c` on its own line, and a last line with the total when some
/// were left out. Empty when the texts are the same.
std::string describe(const Comparison& c, const std::string& file);

/// A JSON pointer's reference token for `key` (RFC 6901: "~" → "~0", "/" → "~1").
std::string pointer_token(std::string_view key);

}  // namespace rimu::golden
