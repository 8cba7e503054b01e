#pragma once
// `rimuctl eval --plot`: ε, ΔV, ΔS against time for a run and its baseline, as a PNG. The
// curves go to CSV files that plot_eval.py (matplotlib through Debian's /usr/bin/python3,
// started with posix_spawn) draws.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/eval/error_growth.hpp"
#include "core/eval/run_evaluation.hpp"

namespace rimu::ctl {

struct PlotSeries {
  std::string label;
  std::vector<eval::CurvePoint> curve;
};

/// Where plot_eval.py is: `env_override` (RIMU_PLOT_SCRIPT) when set and not empty, else
/// the data directory beside the program `exe`: ../share/rimu/plot_eval.py for an install
/// with any prefix, and the copy the build puts at the same place beside its bin/.
std::filesystem::path plot_script_path(const char* env_override, const std::filesystem::path& exe);

/// Draws the PNG; false with `error` saying what to install or what failed.
bool write_eval_plot(const std::string& png, const PlotSeries& run,
                     const std::optional<PlotSeries>& baseline, const eval::NoiseFloor& floor_at_T,
                     std::string& error);

}  // namespace rimu::ctl
