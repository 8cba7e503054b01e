#pragma once
// The navigation yardstick (METHOD.md "The yardstick", rimuctl eval --nav): free-inertial
// strapdown integrations (core/eval/strapdown) of a stream of increments, each started from
// the truth's state at a window start, scored by the horizontal position, horizontal velocity
// and heading error after fixed horizons (60 s, 120 s), pooled over the windows. Besides a
// run's outputs the same windows are scored on the truth's own increments (the validation:
// ≈ 0) and on the truth's increments plus white noise at the sensor's densities (the floor).
// Reading the files is the caller's; this is the arithmetic.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/eval/gnss_ins.hpp"
#include "core/eval/strapdown.hpp"

namespace rimu::eval {

/// One increment over (t − dt, t] in the body frame B.
struct NavIncrement {
  double t = 0.0, dt = 0.0;
  Eigen::Vector3d dth = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
};

/// The truth sampled at the stream's sample times (rimu-sim --truth): the state and the
/// instantaneous body-frame rate and specific force.
struct NavTruth {
  std::vector<double> t;
  std::vector<NavState> state;
  std::vector<Eigen::Vector3d> w, f;
  /// The exact increments over (t_{i−1}, t_i] when the truth states them (rimu-sim's "dth",
  /// "dv"; entry 0 unused): then used instead of the trapezoid of w and f.
  std::vector<Eigen::Vector3d> dth, dv;
  /// The running sum [rad] of the gyros' Gauss–Markov bias in B when the truth states it
  /// (rimu-sim's "nb"): its z part is the bias instability on the platform axis.
  std::vector<Eigen::Vector3d> gyro_instability;
  NavEarth earth;
  std::optional<double> first_moving;  ///< the first sample that does not stand

  bool empty() const { return t.empty(); }
  /// The state at time `at` in [t.front(), t.back()]: position and velocity interpolated
  /// linearly, attitude by slerp, between the neighbouring samples.
  NavState state_at(double at) const;
  /// The index of the first sample at or after `at` (size() when none).
  std::size_t sample_at_or_after(double at) const;
};

/// The truth's increments sample to sample: its exact ones (dth, dv) when it has them, else
/// the trapezoid of ω and f over [t_{i−1}, t_i].
std::vector<NavIncrement> truth_increments(const NavTruth& truth);

/// The truth's increments over each of `intervals`' (t − dt, t] (the running sum of its
/// sample-to-sample increments, taken proportionally inside a sample interval): what a perfect
/// sensor sending at the run's instants would give. Intervals outside the truth are left out.
std::vector<NavIncrement> truth_increments_over(const NavTruth& truth, const std::vector<NavIncrement>& intervals);

/// `inc` plus white noise: per axis σ_θ = N_g·√dt, σ_v = N_a·√dt (densities in rad/s/√Hz
/// and m/s²/√Hz), drawn from a fixed-seed generator (mt19937_64, Box–Muller).
std::vector<NavIncrement> add_white_noise(const std::vector<NavIncrement>& inc, const Eigen::Vector3d& gyro_density,
                                          const Eigen::Vector3d& acc_density, std::uint64_t seed);

/// The truth's sample-to-sample increments `inc` (truth_increments, perhaps with noise added)
/// plus the gyros' bias instability on the platform axis, B's z (the steps of the truth's
/// gyro_instability z): what no rotation about that axis modulates. With the white noise, the
/// floor a single-axis rotation can reach. Unchanged when the truth does not state it.
std::vector<NavIncrement> add_axial_instability(std::vector<NavIncrement> inc, const NavTruth& truth);

/// The errors at one horizon: nav − truth.
struct NavError {
  double pos_h = 0.0;    ///< horizontal position error [m]
  double vel_h = 0.0;    ///< horizontal velocity error [m/s]
  double heading = 0.0;  ///< |rotation error about the local vertical| [rad]
};

/// One window: where it started (the first increment's interval start) and its errors per
/// horizon (absent when the increments end before it).
struct NavWindow {
  double start = 0.0;
  std::vector<std::optional<NavError>> at;
};

/// The error of `nav` against `truth` (east/north from the positions' difference, heading the
/// up component of the rotation vector of C_nav·C_truthᵀ), signed components for
/// interpolation: (dE, dN, dvE, dvN, dψ).
Eigen::Matrix<double, 5, 1> nav_error_components(const NavState& nav, const NavState& truth);

/// Integrates `inc` in every window: from the first increment whose interval starts at or
/// after each of `starts` (within 1 µs), initial state = the truth at that interval's start;
/// the errors at exactly start + each of `horizons` interpolated linearly between the outputs
/// around it. Increments are used as they come (gaps are integrated over, not filled).
std::vector<NavWindow> evaluate_nav(const std::vector<NavIncrement>& inc, const NavTruth& truth,
                                    const std::vector<double>& starts, const std::vector<double>& horizons);

/// The aided yardstick's GNSS: positions every `gnss_period_s` with the tuning's σ, white
/// noise from a fixed seed (the same fixes for every input of one truth).
struct AidingOptions {
  GnssInsTuning tuning;
  double gnss_period_s = 1.0;
  std::uint64_t seed = 1;
};

/// The aided yardstick (rimuctl eval --nav --aided): one GNSS/INS filter (core/eval/gnss_ins)
/// started from the truth's state at the first increment whose interval starts at or after
/// `start`, aided with the truth's position plus the GNSS's noise at the first increment end
/// at or after each GNSS epoch (start + k·period). At the first increment end at or after each
/// of `outages` a copy of the filter goes on free-inertial with the sensor errors it had
/// estimated; each copy is one window, started at that instant and scored at its horizons as
/// evaluate_nav's. The same filter stays aided for later outages.
std::vector<NavWindow> evaluate_outages(const std::vector<NavIncrement>& inc, const NavTruth& truth, double start,
                                        std::vector<double> outages, const std::vector<double>& horizons,
                                        const AidingOptions& aiding);

/// Mean, RMS and maximum of one quantity over windows.
struct NavStat {
  std::size_t n = 0;
  double mean = 0.0, rms = 0.0, max = 0.0;
};
struct NavSummary {
  std::vector<NavStat> pos_h, vel_h, heading;  ///< per horizon (heading in rad)
};
/// Pools windows (of one or several runs/draws) per horizon.
NavSummary summarise_nav(const std::vector<NavWindow>& windows, std::size_t horizons);

/// Window starts: from `first` every `every` seconds while start + `longest` ≤ `last`,
/// each moved to the first truth sample at or after it.
std::vector<double> nav_window_starts(const NavTruth& truth, double first, double every, double longest, double last);

}  // namespace rimu::eval
