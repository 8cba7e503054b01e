#include "core/rm/rm_options.hpp"

#include <cmath>
#include <string>

namespace rimu {

const char* to_string(BiasMethod m) { return m == BiasMethod::mean ? "mean" : "harmonic"; }
const char* to_string(IndexAcquisition m) { return m == IndexAcquisition::wide ? "wide" : "start"; }
const char* to_string(CouplingMethod m) {
  switch (m) {
    case CouplingMethod::joint: return "joint";
    case CouplingMethod::axis: return "axis";
    case CouplingMethod::none: return "none";
  }
  return "joint";
}

namespace {
bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
}  // namespace

Expected<void> RmOptions::validate() const {
  // The keys of the config file have their ranges in its schema (config/daemon_config.cpp),
  // in the file's units, once; what is left here spans fields, or is a tuning constant the
  // file has no key for.
  if (points < 1 || magnets % points != 0)
    return Error::at(&magnets, "/magnets", std::to_string(magnets) + " magnets cannot be split into " + std::to_string(points) +
                                     " control points: must be a multiple of points");
  if (!finite_in(axial_bias_min_s, 0.0, axial_bias_window_s))
    return Error::at(&axial_bias_min_s, "/axial_bias_min_s", "must be 0..axial_bias_window_s");
  if (max_sample_rate_hz * max_rev_period_s > 5.0e5)
    return Error::at(&max_rev_period_s, "/max_rev_period_s", "max_sample_rate_hz × max_rev_period_s must be ≤ 500000 samples");
  // Tuning constants without a key (only code sets them).
  if (!finite_in(vibration_sigmas, 1.0, 1000.0)) return Error::at(&vibration_sigmas, "/vibration_sigmas", "must be 1..1000");
  if (!finite_in(still_rate_rad_s, 1e-5, 1.0)) return Error::at(&still_rate_rad_s, "/still_rate_rad_s", "must be 1e-5..1 rad/s");
  if (!finite_in(still_force_m_s2, 1e-4, 10.0)) return Error::at(&still_force_m_s2, "/still_force_m_s2", "must be 1e-4..10 m/s²");
  if (!finite_in(rough_ratio, 1.5, 1e6)) return Error::at(&rough_ratio, "/rough_ratio", "must be 1.5..1e6");
  if (!finite_in(axial_zupt_max_rad_s, 0.0, 1.0)) return Error::at(&axial_zupt_max_rad_s, "/axial_zupt_max_rad_s", "must be 0..1 rad/s");
  if (!finite_in(axial_acc_max_change, 0.0, 10.0))
    return Error::at(&axial_acc_max_change, "/axial_acc_max_change", "must be 0..10 m/s²");
  if (!finite_in(axial_acc_max_drift, 0.0, 10.0))
    return Error::at(&axial_acc_max_drift, "/axial_acc_max_drift", "must be 0..10 m/s²");
  if (!finite_in(in_plane_scale_max_elevation_deg, 0.0, 10.0))
    return Error::at(&in_plane_scale_max_elevation_deg, "/in_plane_scale_max_elevation_deg", "must be 0..10°");
  if (!finite_in(in_plane_scale_max_change, 0.0, 0.1))
    return Error::at(&in_plane_scale_max_change, "/in_plane_scale_max_change", "must be 0..0.1");
  if (!finite_in(in_plane_scale_max_drift, 0.0, 0.1))
    return Error::at(&in_plane_scale_max_drift, "/in_plane_scale_max_drift", "must be 0..0.1");
  if (!finite_in(vertical_tolerance_deg, 0.0, 45.0))
    return Error::at(&vertical_tolerance_deg, "/vertical_tolerance_deg", "must be 0..45");
  if (!finite_in(min_width_ratio, 0.0, 0.9)) return Error::at(&min_width_ratio, "/min_width_ratio", "must be 0..0.9");
  if (!finite_in(motion_threshold_rad_s, 1e-4, 10.0))
    return Error::at(&motion_threshold_rad_s, "/motion_threshold_rad_s", "must be 1e-4..10 rad/s");
  if (!finite_in(stop_s, 0.0, 3600.0)) return Error::at(&stop_s, "/stop_s", "must be 0..3600 s");
  if (!finite_in(gap_factor, 1.5, 1000.0)) return Error::at(&gap_factor, "/gap_factor", "must be 1.5..1000");
  return {};
}

std::size_t RmOptions::buffer_capacity() const {
  return static_cast<std::size_t>(std::ceil(max_sample_rate_hz * max_rev_period_s)) + 16;
}

}  // namespace rimu
