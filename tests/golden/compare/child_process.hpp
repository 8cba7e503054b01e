#pragma once
// Runs a program in a given working directory and captures what it writes: the golden test
// runs the real rimuctl and rimud from tests/golden/ with the bare stream name, as the
// golden files were made (INTERFACES.md "Golden files").
#include <filesystem>
#include <string>
#include <vector>

namespace rimu::golden {

struct ChildResult {
  int exit_code = -1;  ///< exit status, 128 + signal when killed, 126 when `cwd` could not be entered, 127 when exec failed
  std::string out;     ///< everything written to stdout
  std::string err;     ///< everything written to stderr
};

/// Runs `program` (a path) with `args` in `cwd`, stdin empty, and waits for it. stdout and
/// stderr go to anonymous memory files (no pipe to drain while it runs, nothing left behind).
/// Throws std::runtime_error when the process cannot be started at all.
ChildResult run_in_directory(const std::filesystem::path& cwd, const std::string& program,
                             const std::vector<std::string>& args);

}  // namespace rimu::golden
