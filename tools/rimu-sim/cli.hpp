#pragma once
// rimu-sim's command line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rimu::sim {

struct CommandLine {
  std::optional<std::string> config;  ///< --config FILE
  std::vector<std::string> sets;      ///< --set KEY=VALUE, in order
  std::optional<std::string> out;     ///< --out FILE ("-": stdout)
  std::optional<std::string> truth;   ///< --truth FILE ("-": stdout)
  std::optional<std::uint64_t> seed;  ///< --seed N
  bool print_config = false;          ///< --print-config: effective config to stdout, exit
  bool help = false;
  bool version = false;
};

/// Parses argv; on error returns nullopt and sets `error`.
std::optional<CommandLine> parse_command_line(const std::vector<std::string>& args, std::string& error);

const char* usage();

}  // namespace rimu::sim
