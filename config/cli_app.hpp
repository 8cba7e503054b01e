#pragma once
// CLI11 as rimu's programs use it (rimud, rimuctl, rimu-sim): help generated from the
// option definitions, and the command-line exit statuses of INTERFACES.md — `--help` and
// `--version` exit EX_OK, an unknown flag or a bad value exits EX_USAGE naming the flag.
// Here in config/, below daemon/ and tools/, so that rimud and the tools share it (what
// only the tools use, the strict number options, is tools/cli/).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace rimu::cli {

/// The settings every rimu program and subcommand shares: a repeated option keeps its last
/// value (as the hand-written parsers did), help columns wide enough for `--flag VALUE`.
/// Subcommands added afterwards inherit them.
void configure(CLI::App& app);

/// Parses the command line. nullopt: go on and run. Otherwise the exit status to end with
/// at once: EX_OK after --help / --version (printed on stdout), EX_USAGE after an error
/// (on stderr: the program and subcommand, what is wrong, and where the help is).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

/// A check that a file name or other text value is not empty ("--jsonl ''").
CLI::Validator non_empty();

}  // namespace rimu::cli
