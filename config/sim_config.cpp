#include "config/sim_config.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#include "config/json_reader.hpp"

namespace rimu::config {
namespace {

using sim::SimOptions;

// Per-axis parameters accept one number for all three axes.
constexpr bool per_axis = true;

// The triad geometry and asymmetry of issue 19 (the same keys for both triads).
void read_axes(ObjectReader& r, std::array<double, 3>& non_orthogonality, std::array<double, 3>& case_misalignment,
               std::array<double, 3>& asymmetry) {
  r.read_numbers("non_orthogonality_mrad", non_orthogonality, NumberRange::closed(-100, 100), per_axis);
  r.read_numbers("case_misalignment_mrad", case_misalignment, NumberRange::closed(-100, 100), per_axis);
  r.read_numbers("scale_asymmetry_ppm", asymmetry, NumberRange::closed(-1e5, 1e5), per_axis);
}

// g-sensitivity: 9 numbers (row-major 3×3), 3 (the diagonal, per axis) or 1 (every axis's).
void read_g_sensitivity(ObjectReader& r, std::array<double, 9>& g) {
  const char* key = "g_sensitivity_dps_per_g";
  if (!r.has(key)) return;
  std::vector<double> v;
  if (r.get(key)->is_number()) {
    r.read_number(key, g[0], NumberRange::closed(-10, 10));
    v.assign(3, g[0]);
  } else {
    r.read_numbers(key, v, 1, 9, NumberRange::closed(-10, 10));
  }
  if (v.size() == 9) {
    std::copy(v.begin(), v.end(), g.begin());
  } else if (v.size() == 3) {
    g.fill(0.0);
    for (std::size_t i = 0; i < 3; ++i) g[4 * i] = v[i];
  } else {
    throw ConfigError(r.pointer_of(key), "expected 9 numbers (row-major 3x3), 3 (the diagonal) or one, got " +
                                              std::to_string(v.size()));
  }
}

void read_gyro(ObjectReader& r, sim::GyroOptions& g) {
  r.read_number("range_dps", g.range_dps, NumberRange::positive(1e5));
  r.read_numbers("turn_on_bias_dps", g.turn_on_bias_dps, NumberRange::closed(-1e4, 1e4), per_axis);
  r.read_numbers("bias_instability_dph", g.bias_instability_dph, NumberRange::non_negative(1e6), per_axis);
  r.read_numbers("bias_corr_time_s", g.bias_corr_time_s, NumberRange::positive(1e9), per_axis);
  r.read_numbers("noise_density_dps_rthz", g.noise_density_dps_rthz, NumberRange::non_negative(1e3), per_axis);
  r.read_numbers("scale_error_ppm", g.scale_error_ppm, NumberRange::closed(-1e6, 1e6), per_axis);
  r.read_numbers("misalignment_mrad", g.misalignment_mrad, NumberRange::closed(-1000, 1000), per_axis);
  read_axes(r, g.non_orthogonality_mrad, g.case_misalignment_mrad, g.scale_asymmetry_ppm);
  read_g_sensitivity(r, g.g_sensitivity_dps_per_g);
  r.read_numbers("warmup_bias_dps", g.warmup_bias_dps, NumberRange::closed(-1e4, 1e4), per_axis);
  r.read_numbers("warmup_tau_s", g.warmup_tau_s, NumberRange::positive(1e9), per_axis);
}

void read_acc(ObjectReader& r, sim::AccOptions& a) {
  r.read_number("range_g", a.range_g, NumberRange::positive(1e3));
  r.read_numbers("turn_on_bias_mg", a.turn_on_bias_mg, NumberRange::closed(-1e5, 1e5), per_axis);
  r.read_numbers("bias_instability_mg", a.bias_instability_mg, NumberRange::non_negative(1e5), per_axis);
  r.read_numbers("bias_corr_time_s", a.bias_corr_time_s, NumberRange::positive(1e9), per_axis);
  r.read_numbers("noise_density_ug_rthz", a.noise_density_ug_rthz, NumberRange::non_negative(1e7), per_axis);
  r.read_numbers("scale_error_ppm", a.scale_error_ppm, NumberRange::closed(-1e6, 1e6), per_axis);
  r.read_numbers("misalignment_mrad", a.misalignment_mrad, NumberRange::closed(-1000, 1000), per_axis);
  read_axes(r, a.non_orthogonality_mrad, a.case_misalignment_mrad, a.scale_asymmetry_ppm);
  r.read_numbers("warmup_bias_mg", a.warmup_bias_mg, NumberRange::closed(-1e5, 1e5), per_axis);
  r.read_numbers("warmup_tau_s", a.warmup_tau_s, NumberRange::positive(1e9), per_axis);
}

void read_change(ObjectReader& r, sim::RateChange& c) {
  if (!r.has("at_s")) throw ConfigError(r.pointer_of("at_s"), "required");
  r.read_number("at_s", c.at_s, NumberRange::non_negative(1e9));
  r.read_number("rate_dps", c.rate_dps, NumberRange::closed(-1e5, 1e5));
}

void read_platform(ObjectReader& r, sim::PlatformOptions& p) {
  r.read_number("locked_s", p.locked_s, NumberRange::non_negative(1e9));
  r.read_number("ramp_s", p.ramp_s, NumberRange::non_negative(1e4));
  r.read_number("rate_dps", p.rate_dps, NumberRange::closed(-1e5, 1e5));
  r.read_list("changes", p.changes, read_change);
  r.read_list("ripple", p.ripple, [](ObjectReader& h, sim::RippleHarmonic& x) {
    h.read_integer("harmonic", x.harmonic, 1, 1000);
    h.read_number("amplitude", x.amplitude, NumberRange::closed(-0.5, 0.5));
    h.read_number("phase_deg", x.phase_deg, NumberRange::closed(-3600, 3600));
  });
  r.read_number("mount_tilt_deg", p.mount_tilt_deg, {0.0, 90.0, false, true});
  r.read_number("mount_tilt_azimuth_deg", p.mount_tilt_azimuth_deg, NumberRange::closed(-360, 360));
  r.read_numbers("lever_arm_m", p.lever_arm_m, NumberRange::closed(-10, 10));
}

void read_reed(ObjectReader& r, sim::ReedOptions& o) {
  r.read_integer("magnets", o.magnets, 1, 16);
  r.read_numbers("angle_error_deg", o.angle_error_deg, 0, 16, NumberRange::closed(-45, 45));
  r.read_number("half_width_deg", o.half_width_deg, NumberRange::positive(90));
  r.read_number("bounce_s", o.bounce_s, NumberRange::non_negative(1));
  r.read_number("bounce_probability", o.bounce_probability, NumberRange::closed(0, 1));
  r.read_integer("bounce_max_pairs", o.bounce_max_pairs, 1, 100);
  r.read_number("miss_probability", o.miss_probability, NumberRange::closed(0, 1));
  r.read_number("spurious_rate_hz", o.spurious_rate_hz, NumberRange::non_negative(1e3));
  r.read_number("spurious_duration_s", o.spurious_duration_s, NumberRange::positive(10));
  r.read("initial_edge", o.initial_edge);
}

void read_vehicle(ObjectReader& r, sim::VehicleOptions& v) {
  r.read_numbers("attitude_deg", v.attitude_deg, NumberRange::closed(-360, 360));
  r.read_number("latitude_deg", v.latitude_deg, NumberRange::closed(-90, 90));
  r.read_number("gravity_mps2", v.gravity_mps2, NumberRange::closed(0, 100));  // 0: normal gravity
  r.read("earth_rate", v.earth_rate);
  r.read_number("yaw_ramp_s", v.yaw_ramp_s, NumberRange::non_negative(1e4));
  r.read_list("yaw_changes", v.yaw_changes, read_change);
  r.read_enum("profile", v.profile,
              {{"none", sim::DriveProfile::none},
               {"gentle", sim::DriveProfile::gentle},
               {"drive", sim::DriveProfile::drive},
               {"rough", sim::DriveProfile::rough}});
  r.read_enum("mounting", v.mounting,
              {{"vertical", sim::Mounting::vertical},
               {"lateral", sim::Mounting::lateral},
               {"longitudinal", sim::Mounting::longitudinal}});
  r.read_number("standstill_s", v.standstill_s, NumberRange::non_negative(1e9));
  r.read_list("segments", v.segments, [](ObjectReader& s, sim::DriveSegment& seg) {
    if (!s.has("duration_s")) throw ConfigError(s.pointer_of("duration_s"), "required");
    s.read_number("duration_s", seg.duration_s, NumberRange::positive(1e9));
    s.read_number("accel_mps2", seg.accel_mps2, NumberRange::closed(-20, 20));
    s.read_number("yaw_rate_dps", seg.yaw_rate_dps, NumberRange::closed(-180, 180));
    s.read("stop", seg.stop);
  });
  r.read_number("jerk_mps3", v.jerk_mps3, NumberRange::non_negative(1e3));
  r.read_number("vibration", v.vibration, NumberRange::non_negative(100));
  r.read_number("road", v.road, NumberRange::non_negative(100));
  r.read_number("terrain", v.terrain, NumberRange::non_negative(100));
}

void read_output(ObjectReader& r, sim::OutputOptions& o) {
  if (const nlohmann::json* items = r.get("items")) {
    const std::string p = r.pointer_of("items");
    if (!items->is_array()) ObjectReader::throw_type(p, "array of item names", *items);
    std::string names;
    for (sim::OutputItem i : sim::all_output_items()) names += (names.empty() ? "\"" : ", \"") + std::string(to_string(i)) + "\"";
    std::vector<sim::OutputItem> list;
    for (std::size_t i = 0; i < items->size(); ++i) {
      const nlohmann::json& v = (*items)[i];
      const auto item = v.is_string() ? sim::output_item_from_string(v.get<std::string>()) : std::nullopt;
      if (!item) ObjectReader::throw_type(pointer_append(p, std::to_string(i)), "one of " + names, v);
      list.push_back(*item);
    }
    o.items = std::move(list);
  }
  r.read_enum("precision", o.precision,
              {{"float32", sim::OutputPrecision::float32},
               {"fp1220", sim::OutputPrecision::fp1220},
               {"fp1632", sim::OutputPrecision::fp1632},
               {"float64", sim::OutputPrecision::float64}});
  r.read_unsigned("packet_counter_start", o.packet_counter_start);
  r.read_unsigned("sample_time_fine_start", o.sample_time_fine_start);
  r.read("bridge_edges", o.bridge_edges);
  r.read_integer("bridge_mid", o.bridge_mid, 0, 255);
  r.read_unsigned("edge_seq_start", o.edge_seq_start);
  r.read_number("frame_delay_us", o.frame_delay_us, NumberRange::non_negative(1e6));
}

template <std::size_t N>
nlohmann::json arr(const std::array<double, N>& a) {
  return nlohmann::json(std::vector<double>(a.begin(), a.end()));
}

nlohmann::json changes_json(const std::vector<sim::RateChange>& changes) {
  nlohmann::json j = nlohmann::json::array();
  for (const sim::RateChange& c : changes) j.push_back({{"at_s", c.at_s}, {"rate_dps", c.rate_dps}});
  return j;
}

}  // namespace

sim::SimOptions load_sim_options(const nlohmann::json& doc, const sim::SimOptions& base) {
  SimOptions o = base;
  ObjectReader top(doc, "");
  top.read_number("duration_s", o.duration_s, NumberRange::positive(1e8));
  top.read_unsigned("seed", o.seed);
  top.read_object("sensor", [&](ObjectReader& s) {
    s.read_number("rate_hz", o.sensor.rate_hz, NumberRange::positive(10000));
    s.read_enum("sampling", o.sensor.sampling, {{"point", sim::Sampling::point}, {"mean", sim::Sampling::mean}});
    s.read_number("internal_rate_hz", o.sensor.internal_rate_hz, NumberRange::closed(800, 100000));
    s.read_enum("deltav_frame", o.sensor.deltav_frame,
                {{"end", sim::DeltaVFrame::end}, {"start", sim::DeltaVFrame::start}});
    s.read_number("hr_delay_s", o.sensor.hr_delay_s, NumberRange::closed(0, 0.1));
    s.read_object("gyro", [&](ObjectReader& g) { read_gyro(g, o.sensor.gyro); });
    s.read_object("acc", [&](ObjectReader& a) { read_acc(a, o.sensor.acc); });
  });
  top.read_object("platform", [&](ObjectReader& r) { read_platform(r, o.platform); });
  top.read_object("reed", [&](ObjectReader& r) { read_reed(r, o.reed); });
  top.read_object("vehicle", [&](ObjectReader& r) { read_vehicle(r, o.vehicle); });
  top.read_object("output", [&](ObjectReader& r) { read_output(r, o.output); });
  top.finish();
  if (const auto ok = sim::validate(o); !ok) throw ConfigError(ok.error().pointer, ok.error().message);
  return o;
}

nlohmann::json sim_options_to_json(const sim::SimOptions& o) {
  nlohmann::json j;
  j["duration_s"] = o.duration_s;
  j["seed"] = o.seed;

  const sim::GyroOptions& g = o.sensor.gyro;
  const sim::AccOptions& a = o.sensor.acc;
  j["sensor"] = {
      {"rate_hz", o.sensor.rate_hz},
      {"sampling", sim::to_string(o.sensor.sampling)},
      {"internal_rate_hz", o.sensor.internal_rate_hz},
      {"deltav_frame", sim::to_string(o.sensor.deltav_frame)},
      {"hr_delay_s", o.sensor.hr_delay_s},
      {"gyro",
       {{"range_dps", g.range_dps},
        {"turn_on_bias_dps", arr(g.turn_on_bias_dps)},
        {"bias_instability_dph", arr(g.bias_instability_dph)},
        {"bias_corr_time_s", arr(g.bias_corr_time_s)},
        {"noise_density_dps_rthz", arr(g.noise_density_dps_rthz)},
        {"scale_error_ppm", arr(g.scale_error_ppm)},
        {"misalignment_mrad", arr(g.misalignment_mrad)},
        {"non_orthogonality_mrad", arr(g.non_orthogonality_mrad)},
        {"case_misalignment_mrad", arr(g.case_misalignment_mrad)},
        {"scale_asymmetry_ppm", arr(g.scale_asymmetry_ppm)},
        {"g_sensitivity_dps_per_g", arr(g.g_sensitivity_dps_per_g)},
        {"warmup_bias_dps", arr(g.warmup_bias_dps)},
        {"warmup_tau_s", arr(g.warmup_tau_s)}}},
      {"acc",
       {{"range_g", a.range_g},
        {"turn_on_bias_mg", arr(a.turn_on_bias_mg)},
        {"bias_instability_mg", arr(a.bias_instability_mg)},
        {"bias_corr_time_s", arr(a.bias_corr_time_s)},
        {"noise_density_ug_rthz", arr(a.noise_density_ug_rthz)},
        {"scale_error_ppm", arr(a.scale_error_ppm)},
        {"misalignment_mrad", arr(a.misalignment_mrad)},
        {"non_orthogonality_mrad", arr(a.non_orthogonality_mrad)},
        {"case_misalignment_mrad", arr(a.case_misalignment_mrad)},
        {"scale_asymmetry_ppm", arr(a.scale_asymmetry_ppm)},
        {"warmup_bias_mg", arr(a.warmup_bias_mg)},
        {"warmup_tau_s", arr(a.warmup_tau_s)}}},
  };

  const sim::PlatformOptions& p = o.platform;
  nlohmann::json ripple = nlohmann::json::array();
  for (const sim::RippleHarmonic& h : p.ripple) {
    ripple.push_back({{"harmonic", h.harmonic}, {"amplitude", h.amplitude}, {"phase_deg", h.phase_deg}});
  }
  j["platform"] = {
      {"locked_s", p.locked_s},
      {"ramp_s", p.ramp_s},
      {"rate_dps", p.rate_dps},
      {"changes", changes_json(p.changes)},
      {"ripple", ripple},
      {"mount_tilt_deg", p.mount_tilt_deg},
      {"mount_tilt_azimuth_deg", p.mount_tilt_azimuth_deg},
      {"lever_arm_m", arr(p.lever_arm_m)},
  };

  const sim::ReedOptions& r = o.reed;
  j["reed"] = {
      {"magnets", r.magnets},
      {"angle_error_deg", r.angle_error_deg},
      {"half_width_deg", r.half_width_deg},
      {"bounce_s", r.bounce_s},
      {"bounce_probability", r.bounce_probability},
      {"bounce_max_pairs", r.bounce_max_pairs},
      {"miss_probability", r.miss_probability},
      {"spurious_rate_hz", r.spurious_rate_hz},
      {"spurious_duration_s", r.spurious_duration_s},
      {"initial_edge", r.initial_edge},
  };
  if (r.angle_error_deg.empty()) j["reed"]["angle_error_deg"] = nlohmann::json::array();

  const sim::VehicleOptions& v = o.vehicle;
  nlohmann::json segments = nlohmann::json::array();
  for (const sim::DriveSegment& seg : v.segments) {
    segments.push_back({{"duration_s", seg.duration_s},
                        {"accel_mps2", seg.accel_mps2},
                        {"yaw_rate_dps", seg.yaw_rate_dps},
                        {"stop", seg.stop}});
  }
  j["vehicle"] = {
      {"attitude_deg", arr(v.attitude_deg)},
      {"latitude_deg", v.latitude_deg},
      {"gravity_mps2", v.gravity_mps2},
      {"earth_rate", v.earth_rate},
      {"yaw_ramp_s", v.yaw_ramp_s},
      {"yaw_changes", changes_json(v.yaw_changes)},
      {"profile", to_string(v.profile)},
      {"mounting", to_string(v.mounting)},
      {"standstill_s", v.standstill_s},
      {"segments", segments},
      {"jerk_mps3", v.jerk_mps3},
      {"vibration", v.vibration},
      {"road", v.road},
      {"terrain", v.terrain},
  };

  const sim::OutputOptions& out = o.output;
  nlohmann::json items = nlohmann::json::array();
  for (sim::OutputItem i : out.items) items.push_back(to_string(i));
  j["output"] = {
      {"items", items},
      {"precision", to_string(out.precision)},
      {"packet_counter_start", out.packet_counter_start},
      {"sample_time_fine_start", out.sample_time_fine_start},
      {"bridge_edges", out.bridge_edges},
      {"bridge_mid", out.bridge_mid},
      {"edge_seq_start", out.edge_seq_start},
      {"frame_delay_us", out.frame_delay_us},
  };
  return j;
}

}  // namespace rimu::config
