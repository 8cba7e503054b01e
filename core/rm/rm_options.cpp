#include "core/rm/rm_options.hpp"

#include <cmath>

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

std::optional<std::string> RmOptions::validate() const {
  if (mode != RmMode::paper && mode != RmMode::increment && mode != RmMode::continuous)
    return "mode: must be paper, increment or continuous";
  if (points != 1 && points != 2 && points != 4) return "points: must be 1, 2 or 4";
  if (bias != BiasMethod::harmonic && bias != BiasMethod::mean)
    return "bias: must be harmonic or mean";
  if (!finite_in(passthrough_period_s, 0.001, 60.0))
    return "passthrough_period_s: must be 0.001..60 s";
  if (!finite_in(axial_bias_window_s, 0.1, 3600.0))
    return "axial_bias_window_s: must be 0.1..3600 s";
  if (!finite_in(axial_bias_margin_s, 0.0, 5.0)) return "axial_bias_margin_s: must be 0..5 s";
  if (!finite_in(axial_bias_min_s, 0.0, axial_bias_window_s))
    return "axial_bias_min_s: must be 0..axial_bias_window_s";
  if (axial_scale_revs < 1 || axial_scale_revs > 1000) return "axial_scale_revs: must be 1..1000";
  if (coupling != CouplingMethod::joint && coupling != CouplingMethod::axis &&
      coupling != CouplingMethod::none)
    return "coupling: must be joint, axis or none";
  if (coupling_revs < 1 || coupling_revs > 100000) return "coupling_revs: must be 1..100000";
  if (coupling_lock_revs < 1 || coupling_lock_revs > 100000) return "coupling_lock_revs: must be 1..100000";
  if (bias_revs < 1 || bias_revs > 100000) return "bias_revs: must be 1..100000";
  if (!finite_in(gyro_noise_density, 1e-9, 1.0)) return "gyro_noise_density: must be 1e-9..1 rad/s/√Hz";
  if (!finite_in(acc_noise_density, 1e-9, 10.0)) return "acc_noise_density: must be 1e-9..10 m/s²/√Hz";
  if (!finite_in(standstill_revs, 0.25, 100.0)) return "standstill_revs: must be 0.25..100";
  if (!finite_in(vibration_sigmas, 1.0, 1000.0)) return "vibration_sigmas: must be 1..1000";
  if (!finite_in(still_rate_rad_s, 1e-5, 1.0)) return "still_rate_rad_s: must be 1e-5..1 rad/s";
  if (!finite_in(still_force_m_s2, 1e-4, 10.0)) return "still_force_m_s2: must be 1e-4..10 m/s²";
  if (!finite_in(rough_ratio, 1.5, 1e6)) return "rough_ratio: must be 1.5..1e6";
  if (!finite_in(axial_zupt_window_s, 1.0, 3600.0)) return "axial_zupt_window_s: must be 1..3600 s";
  if (!finite_in(axial_zupt_max_rad_s, 0.0, 1.0)) return "axial_zupt_max_rad_s: must be 0..1 rad/s";
  if (!finite_in(vertical_tolerance_deg, 0.0, 45.0))
    return "vertical_tolerance_deg: must be 0..45";
  if (magnets < 2 || magnets > 16 || magnets % points != 0)
    return "magnets: must be 2..16 and a multiple of points";
  if (index != IndexAcquisition::start && index != IndexAcquisition::wide)
    return "index: must be start or wide";
  if (!finite_in(debounce_s, 0.0, 0.1)) return "debounce_s: must be 0..0.1 s";
  if (!finite_in(stall_factor, 1.1, 100.0)) return "stall_factor: must be 1.1..100";
  if (!finite_in(index_tolerance, 0.01, 0.45)) return "index_tolerance: must be 0.01..0.45";
  if (!finite_in(wide_ratio, 1.1, 10.0)) return "wide_ratio: must be 1.1..10";
  if (!finite_in(min_width_ratio, 0.0, 0.9)) return "min_width_ratio: must be 0..0.9";
  if (!finite_in(motion_threshold_rad_s, 1e-4, 10.0))
    return "motion_threshold_rad_s: must be 1e-4..10 rad/s";
  if (!finite_in(stop_s, 0.0, 3600.0)) return "stop_s: must be 0..3600 s";
  if (!finite_in(gap_factor, 1.5, 1000.0)) return "gap_factor: must be 1.5..1000";
  if (!finite_in(max_sample_rate_hz, 1.0, 10000.0))
    return "max_sample_rate_hz: must be 1..10000 Hz";
  if (!finite_in(max_rev_period_s, 0.01, 100.0)) return "max_rev_period_s: must be 0.01..100 s";
  if (max_sample_rate_hz * max_rev_period_s > 5.0e5)
    return "max_rev_period_s: max_sample_rate_hz × max_rev_period_s must be ≤ 500000 samples";
  if (latitude_deg && !finite_in(*latitude_deg, -90.0, 90.0))
    return "latitude_deg: must be -90..90";
  if (axis_azimuth_deg && !finite_in(*axis_azimuth_deg, -360.0, 360.0))
    return "axis_azimuth_deg: must be -360..360";
  return std::nullopt;
}

std::size_t RmOptions::buffer_capacity() const {
  return static_cast<std::size_t>(std::ceil(max_sample_rate_hz * max_rev_period_s)) + 16;
}

}  // namespace rimu
