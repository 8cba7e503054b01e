#pragma once
// rimuctl eval --nav — the navigation yardstick (INTERFACES.md; core/eval/nav_evaluation):
// free-inertial strapdown integrations of a run's `imu` outputs from the truth's state at the
// start of each window, against the same on the truth's own increments (≈ 0: the check of
// frames, signs and gravity) and on the truth plus white noise at the sensor's densities (the
// floor). Horizontal position, velocity and heading error after 60 s and 120 s. With --aided
// the same rows through a GNSS/INS filter instead, scored after each outage's start.
#include <optional>
#include <string>

namespace rimu::ctl {

struct NavEvalOptions {
  std::string jsonl, truth;
  double window = 30.0;                     ///< a window starts every this many seconds
  std::optional<double> from;               ///< first window: S s after the run's first interval starts
  std::optional<double> after_motion;       ///< … or S s after the truth's first moving sample
  bool json = false;
  int floor_draws = 3;                      ///< white-noise draws pooled for the floor
  std::optional<double> gyro_noise, acc_noise;  ///< densities of the floor (SI), else the truth's header
  /// The aided yardstick instead (core/eval/gnss_ins): a GNSS/INS filter from the truth's state
  /// at the first window's place, GNSS positions every second, outages from `aided_for` s later
  /// every `window` s; each outage scored after 60 s and 120 s.
  bool aided = false;
  double aided_for = 120.0;
};

/// Loads, scores, prints; returns the exit status.
int run_eval_nav(const NavEvalOptions& o);

}  // namespace rimu::ctl
