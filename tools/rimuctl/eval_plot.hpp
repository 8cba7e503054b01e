#pragma once
// `rimuctl eval --plot`: ε, ΔV, ΔS against time for a run and its baseline, as a PNG
// (matplotlib through Debian's /usr/bin/python3).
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

bool write_eval_plot(const std::string& png, const PlotSeries& run,
                     const std::optional<PlotSeries>& baseline, const eval::NoiseFloor& floor_at_T,
                     std::string& error);

}  // namespace rimu::ctl
