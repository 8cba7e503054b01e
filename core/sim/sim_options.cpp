#include "core/sim/sim_options.hpp"

#include <algorithm>
#include <cmath>

#include "core/sim/rotations.hpp"
#include "core/units.hpp"

namespace rimu::sim {
namespace {

struct ItemName {
  OutputItem item;
  const char* name;
};
constexpr ItemName item_names[] = {
    {OutputItem::packet_counter, "PacketCounter"},   {OutputItem::sample_time_fine, "SampleTimeFine"},
    {OutputItem::sample_time_coarse, "SampleTimeCoarse"}, {OutputItem::acceleration, "Acceleration"},
    {OutputItem::rate_of_turn, "RateOfTurn"},        {OutputItem::delta_v, "DeltaV"},
    {OutputItem::delta_q, "DeltaQ"},                 {OutputItem::status_word, "StatusWord"},
    {OutputItem::acceleration_hr, "AccelerationHR"}, {OutputItem::rate_of_turn_hr, "RateOfTurnHR"},
};

struct PrecisionName {
  OutputPrecision precision;
  const char* name;
};
constexpr PrecisionName precision_names[] = {
    {OutputPrecision::float32, "float32"},
    {OutputPrecision::fp1220, "fp1220"},
    {OutputPrecision::fp1632, "fp1632"},
    {OutputPrecision::float64, "float64"},
};

std::string num(double v) {
  std::string s = std::to_string(v);
  // std::to_string prints six decimals; trim trailing zeros for readable messages.
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

Expected<void> check_changes(const std::vector<RateChange>& changes, double first_allowed,
                                         double ramp, const std::string& pointer) {
  double earliest = first_allowed;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (!std::isfinite(changes[i].at_s) || changes[i].at_s < earliest) {
      return Error::at(nullptr, "/" + pointer + "/" + std::to_string(i) + "/at_s", "must be at least " + num(earliest) +
                             " s (after the previous change and its ramp)");
    }
    earliest = changes[i].at_s + ramp;
  }
  return {};
}

template <std::size_t N>
Expected<void> check_positive(const std::array<double, N>& v, const std::string& pointer,
                                          bool allow_zero) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0.0 || (!allow_zero && v[i] == 0.0)) {
      return Error::at(nullptr, "/" + pointer + "/" + std::to_string(i), allow_zero ? "must be zero or positive" : "must be positive");
    }
  }
  return {};
}

Expected<void> check_triad(const std::string& base, double range,
                                       const std::string& range_key, const std::array<double, 3>& bi,
                                       const std::string& bi_key, const std::array<double, 3>& tau,
                                       const std::array<double, 3>& noise, const std::string& noise_key) {
  if (!(range > 0.0)) return Error::at(nullptr, "/" + base + "/" + range_key, "must be positive");
  if (auto e = check_positive(bi, base + "/" + bi_key, true); !e) return e;
  if (auto e = check_positive(tau, base + "/bias_corr_time_s", false); !e) return e;
  if (auto e = check_positive(noise, base + "/" + noise_key, true); !e) return e;
  return {};
}

}  // namespace

const char* to_string(DriveProfile p) {
  switch (p) {
    case DriveProfile::none: return "none";
    case DriveProfile::gentle: return "gentle";
    case DriveProfile::drive: return "drive";
    case DriveProfile::rough: return "rough";
  }
  return "?";
}

const char* to_string(Mounting m) {
  switch (m) {
    case Mounting::vertical: return "vertical";
    case Mounting::lateral: return "lateral";
    case Mounting::longitudinal: return "longitudinal";
  }
  return "?";
}

const char* to_string(Sampling s) { return s == Sampling::mean ? "mean" : "point"; }
const char* to_string(DeltaVFrame f) { return f == DeltaVFrame::start ? "start" : "end"; }

const char* to_string(OutputItem item) {
  for (const auto& n : item_names) {
    if (n.item == item) return n.name;
  }
  return "?";
}

std::optional<OutputItem> output_item_from_string(std::string_view name) {
  for (const auto& n : item_names) {
    if (name == n.name) return n.item;
  }
  return std::nullopt;
}

const char* to_string(OutputPrecision p) {
  for (const auto& n : precision_names) {
    if (n.precision == p) return n.name;
  }
  return "?";
}

std::optional<OutputPrecision> output_precision_from_string(std::string_view name) {
  for (const auto& n : precision_names) {
    if (name == n.name) return n.precision;
  }
  return std::nullopt;
}

const std::vector<OutputItem>& all_output_items() {
  static const std::vector<OutputItem> items = [] {
    std::vector<OutputItem> v;
    for (const auto& n : item_names) v.push_back(n.item);
    return v;
  }();
  return items;
}

std::vector<double> magnet_angles_rad(const ReedOptions& reed) {
  std::vector<double> a(static_cast<std::size_t>(std::max(reed.magnets, 0)));
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double error = k < reed.angle_error_deg.size() ? reed.angle_error_deg[k] : 0.0;
    a[k] = (two_pi * static_cast<double>(k)) / static_cast<double>(a.size()) +
           error * deg_to_rad;
  }
  return a;
}

std::uint64_t sample_count(const SimOptions& options) {
  const double n = std::floor(options.duration_s * options.sensor.rate_hz + 1e-9);
  return n < 1.0 ? 1 : static_cast<std::uint64_t>(n);
}

Expected<void> validate(const SimOptions& o) {
  if (!(o.duration_s > 0.0) || !std::isfinite(o.duration_s)) {
    return Error::at(nullptr, "/duration_s", "must be positive");
  }
  // --- sensor ---
  if (!(o.sensor.rate_hz > 0.0 && o.sensor.rate_hz <= 10000.0)) {
    return Error::at(nullptr, "/sensor/rate_hz", "must be in (0, 10000] (SampleTimeFine counts 10 kHz ticks)");
  }
  if (o.duration_s * o.sensor.rate_hz < 1.0) {
    return Error::at(nullptr, "/duration_s", "shorter than one sample interval");
  }
  if (o.sensor.sampling == Sampling::mean) {
    const double m = o.sensor.internal_rate_hz / o.sensor.rate_hz;
    if (!(o.sensor.internal_rate_hz >= 800.0 && o.sensor.internal_rate_hz <= 100000.0)) {
      return Error::at(nullptr, "/sensor/internal_rate_hz", "must be in [800, 100000] Hz");
    }
    if (!(std::abs(m - std::round(m)) <= 1e-9 * m) || std::round(m) < 1.0) {
      return Error::at(nullptr, "/sensor/internal_rate_hz", "must be an integer multiple of sensor/rate_hz (" +
                                                        num(o.sensor.rate_hz) + " Hz)");
    }
  }
  if (!(o.sensor.hr_delay_s >= 0.0 && o.sensor.hr_delay_s < 1.0 / o.sensor.rate_hz)) {
    return Error::at(nullptr, "/sensor/hr_delay_s", "must be zero or positive and shorter than one output interval (" +
                                               num(1.0 / o.sensor.rate_hz) + " s)");
  }
  const GyroOptions& g = o.sensor.gyro;
  if (auto e = check_triad("sensor/gyro", g.range_dps, "range_dps", g.bias_instability_dph,
                           "bias_instability_dph", g.bias_corr_time_s, g.noise_density_dps_rthz,
                           "noise_density_dps_rthz"); !e) {
    return e;
  }
  const AccOptions& a = o.sensor.acc;
  if (auto e = check_triad("sensor/acc", a.range_g, "range_g", a.bias_instability_mg,
                           "bias_instability_mg", a.bias_corr_time_s, a.noise_density_ug_rthz,
                           "noise_density_ug_rthz"); !e) {
    return e;
  }
  if (auto e = check_positive(g.warmup_tau_s, "sensor/gyro/warmup_tau_s", false); !e) return e;
  if (auto e = check_positive(a.warmup_tau_s, "sensor/acc/warmup_tau_s", false); !e) return e;
  // --- platform ---
  const PlatformOptions& p = o.platform;
  if (!(p.locked_s >= 0.0)) return Error::at(nullptr, "/platform/locked_s", "must be zero or positive");
  if (!(p.ramp_s >= 0.0)) return Error::at(nullptr, "/platform/ramp_s", "must be zero or positive");
  if (auto e = check_changes(p.changes, p.locked_s + p.ramp_s, p.ramp_s, "platform/changes"); !e) {
    return e;
  }
  double ripple_sum = 0.0;
  for (std::size_t i = 0; i < p.ripple.size(); ++i) {
    if (p.ripple[i].harmonic < 1) {
      return Error::at(nullptr, "/platform/ripple/" + std::to_string(i) + "/harmonic", "must be at least 1");
    }
    ripple_sum += std::abs(p.ripple[i].amplitude);
  }
  if (ripple_sum >= 0.5) {
    return Error::at(nullptr, "/platform/ripple", "the amplitudes' sum must stay below 0.5");
  }
  if (!(p.mount_tilt_deg >= 0.0 && p.mount_tilt_deg < 90.0)) {
    return Error::at(nullptr, "/platform/mount_tilt_deg", "must be in [0, 90)");
  }
  // --- reed ---
  const ReedOptions& r = o.reed;
  if (r.magnets < 1 || r.magnets > 16) return Error::at(nullptr, "/reed/magnets", "must be 1 to 16");
  if (!r.angle_error_deg.empty() && r.angle_error_deg.size() != static_cast<std::size_t>(r.magnets)) {
    return Error::at(nullptr, "/reed/angle_error_deg", "needs one value per magnet (" + std::to_string(r.magnets) + ") or none");
  }
  if (!(r.half_width_deg > 0.0)) return Error::at(nullptr, "/reed/half_width_deg", "must be positive");
  {
    const std::vector<double> m = magnet_angles_rad(r);
    const double hw = r.half_width_deg * deg_to_rad;
    for (std::size_t k = 0; k < m.size(); ++k) {
      const double next = k + 1 < m.size() ? m[k + 1] : m[0] + two_pi;
      if (next - m[k] <= 2.0 * hw) {
        return Error::at(nullptr, "/reed/half_width_deg", "closure windows of magnets " + std::to_string(k) + " and " +
                               std::to_string((k + 1) % m.size()) + " overlap");
      }
    }
  }
  if (!(r.bounce_s >= 0.0)) return Error::at(nullptr, "/reed/bounce_s", "must be zero or positive");
  if (!(r.bounce_probability >= 0.0 && r.bounce_probability <= 1.0)) {
    return Error::at(nullptr, "/reed/bounce_probability", "must be in [0, 1]");
  }
  if (r.bounce_max_pairs < 1) return Error::at(nullptr, "/reed/bounce_max_pairs", "must be at least 1");
  if (!(r.miss_probability >= 0.0 && r.miss_probability <= 1.0)) {
    return Error::at(nullptr, "/reed/miss_probability", "must be in [0, 1]");
  }
  if (!(r.spurious_rate_hz >= 0.0)) return Error::at(nullptr, "/reed/spurious_rate_hz", "must be zero or positive");
  if (!(r.spurious_duration_s > 0.0)) return Error::at(nullptr, "/reed/spurious_duration_s", "must be positive");
  // --- vehicle ---
  const VehicleOptions& v = o.vehicle;
  if (!(v.latitude_deg >= -90.0 && v.latitude_deg <= 90.0)) {
    return Error::at(nullptr, "/vehicle/latitude_deg", "must be in [-90, 90]");
  }
  if (!(v.gravity_mps2 >= 0.0)) return Error::at(nullptr, "/vehicle/gravity_mps2", "must be positive, or 0 for normal gravity");
  if (!(v.yaw_ramp_s >= 0.0)) return Error::at(nullptr, "/vehicle/yaw_ramp_s", "must be zero or positive");
  if (auto e = check_changes(v.yaw_changes, 0.0, v.yaw_ramp_s, "vehicle/yaw_changes"); !e) return e;
  if (!(v.standstill_s >= 0.0 && std::isfinite(v.standstill_s))) {
    return Error::at(nullptr, "/vehicle/standstill_s", "must be zero or positive");
  }
  if (!(v.jerk_mps3 >= 0.0 && std::isfinite(v.jerk_mps3))) {
    return Error::at(nullptr, "/vehicle/jerk_mps3", "must be zero (the profile's) or positive");
  }
  if (!(v.vibration >= 0.0 && std::isfinite(v.vibration))) {
    return Error::at(nullptr, "/vehicle/vibration", "must be zero or positive");
  }
  if (!(v.road >= 0.0 && std::isfinite(v.road))) return Error::at(nullptr, "/vehicle/road", "must be zero or positive");
  if (!(v.terrain >= 0.0 && std::isfinite(v.terrain))) {
    return Error::at(nullptr, "/vehicle/terrain", "must be zero or positive");
  }
  for (std::size_t i = 0; i < v.segments.size(); ++i) {
    const DriveSegment& seg = v.segments[i];
    const std::string base = "vehicle/segments/" + std::to_string(i);
    if (!(seg.duration_s > 0.0 && std::isfinite(seg.duration_s))) {
      return Error::at(nullptr, "/" + base + "/duration_s", "must be positive");
    }
    if (!(std::abs(seg.accel_mps2) <= 20.0)) return Error::at(nullptr, "/" + base + "/accel_mps2", "must be in [-20, 20]");
    if (!(std::abs(seg.yaw_rate_dps) <= 180.0)) {
      return Error::at(nullptr, "/" + base + "/yaw_rate_dps", "must be in [-180, 180]");
    }
  }
  if (v.drives() && !v.yaw_changes.empty()) {
    return Error::at(nullptr, "/vehicle/yaw_changes", "only with profile \"none\" and no segments (a driving vehicle turns by its route)");
  }
  // --- output ---
  const OutputOptions& out = o.output;
  if (out.items.empty()) return Error::at(nullptr, "/output/items", "must name at least one item");
  for (std::size_t i = 0; i < out.items.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (out.items[i] == out.items[j]) {
        return Error::at(nullptr, "/output/items/" + std::to_string(i), std::string("\"") + to_string(out.items[i]) + "\" listed twice");
      }
    }
  }
  if (out.bridge_mid < 0 || out.bridge_mid > 255) return Error::at(nullptr, "/output/bridge_mid", "must be 0 to 255");
  if (!(out.frame_delay_us >= 0.0 && out.frame_delay_us < 1e6 / o.sensor.rate_hz)) {
    return Error::at(nullptr, "/output/frame_delay_us", "must be at least 0 and less than one sample interval (" +
                                                     num(1e6 / o.sensor.rate_hz) + " us)");
  }
  return {};
}

}  // namespace rimu::sim
