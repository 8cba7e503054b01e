// config/sim_config: the simulator's schema, defaults, validation and the effective config;
// the example files load.
#include <gtest/gtest.h>

#include <filesystem>

#include "config/json_reader.hpp"
#include "config/sim_config.hpp"

namespace rimu::config {
namespace {

using nlohmann::json;

std::string load_error(const std::string& text) {
  try {
    load_sim_options(parse_json_with_comments(text, "test.json"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, EmptyDocumentGivesTheDefaults) {
  const sim::SimOptions o = load_sim_options(json::object());
  const sim::SimOptions d;
  EXPECT_EQ(o.duration_s, 330.0);
  EXPECT_EQ(o.sensor.rate_hz, 100.0);
  EXPECT_EQ(o.sensor.sampling, sim::Sampling::mean);  // the MTi-1 as it samples
  EXPECT_EQ(o.vehicle.gravity_mps2, 0.0);           // normal gravity at the start place
  EXPECT_EQ(o.sensor.internal_rate_hz, 1000.0);
  EXPECT_EQ(o.sensor.deltav_frame, sim::DeltaVFrame::end);
  EXPECT_EQ(o.sensor.hr_delay_s, 0.0);
  EXPECT_EQ(o.sensor.gyro.turn_on_bias_dps, d.sensor.gyro.turn_on_bias_dps);
  EXPECT_EQ(o.sensor.gyro.bias_instability_dph[0], 10.0);
  EXPECT_EQ(o.sensor.gyro.noise_density_dps_rthz[0], 0.007);
  EXPECT_EQ(o.sensor.acc.bias_instability_mg[0], 0.03);
  EXPECT_EQ(o.sensor.acc.noise_density_ug_rthz[0], 120.0);
  EXPECT_EQ(o.platform.locked_s, 30.0);
  EXPECT_EQ(o.platform.ramp_s, 2.0);
  EXPECT_EQ(o.platform.rate_dps, 150.0);
  ASSERT_EQ(o.platform.ripple.size(), 1u);
  EXPECT_EQ(o.platform.ripple[0].amplitude, 0.02);
  EXPECT_EQ(o.reed.magnets, 4);
  EXPECT_EQ(o.vehicle.latitude_deg, 50.45);
  EXPECT_EQ(o.output.items.size(), 5u);
  EXPECT_EQ(o.output.precision, sim::OutputPrecision::float32);
}

TEST(SimConfig, RoundTripThroughTheEffectiveConfig) {
  sim::SimOptions o;
  o.duration_s = 123.0;
  o.seed = 99;
  o.sensor.rate_hz = 40.0;
  o.sensor.sampling = sim::Sampling::mean;
  o.sensor.internal_rate_hz = 2000.0;
  o.sensor.deltav_frame = sim::DeltaVFrame::start;
  o.sensor.hr_delay_s = 0.002;
  o.sensor.gyro.scale_error_ppm = {0, 0, 1000};
  o.sensor.acc.misalignment_mrad = {1, 2, 3, 4, 5, 6};
  o.platform.changes = {{100.0, 0.0}, {110.0, -150.0}};
  o.platform.ripple = {{1, 0.02, 10.0}, {2, 0.005, 0.0}};
  o.platform.mount_tilt_deg = 0.25;
  o.platform.lever_arm_m = {0.004, 0, 0};
  o.reed.angle_error_deg = {0, 0.3, -0.5, 0.2};
  o.vehicle.attitude_deg = {90, 0, 0};
  o.vehicle.yaw_changes = {{50.0, 5.0}};
  o.output.items = {sim::OutputItem::sample_time_fine, sim::OutputItem::acceleration_hr,
                    sim::OutputItem::rate_of_turn_hr};
  o.output.precision = sim::OutputPrecision::fp1632;
  o.output.sample_time_fine_start = 4294000000u;
  o.output.packet_counter_start = 65535;
  const json j = sim_options_to_json(o);
  const sim::SimOptions back = load_sim_options(j);
  EXPECT_EQ(sim_options_to_json(back), j);
  EXPECT_EQ(back.seed, 99u);
  EXPECT_EQ(back.sensor.sampling, sim::Sampling::mean);
  EXPECT_EQ(back.sensor.internal_rate_hz, 2000.0);
  EXPECT_EQ(back.sensor.deltav_frame, sim::DeltaVFrame::start);
  EXPECT_EQ(back.sensor.hr_delay_s, 0.002);
  EXPECT_EQ(back.platform.changes.size(), 2u);
  EXPECT_EQ(back.platform.changes[1].rate_dps, -150.0);
  EXPECT_EQ(back.output.items[1], sim::OutputItem::acceleration_hr);
  EXPECT_EQ(back.output.sample_time_fine_start, 4294000000u);
  // Every key the loader knows is in the effective config (and the other way round).
  EXPECT_EQ(sim_options_to_json(load_sim_options(json::object())).size(), 7u);
}

TEST(SimConfig, DrivingRoundTrip) {
  sim::SimOptions o;
  o.vehicle.profile = sim::DriveProfile::rough;
  o.vehicle.mounting = sim::Mounting::longitudinal;
  o.vehicle.standstill_s = 60.0;
  o.vehicle.segments = {{12.5, 2.0, 0.0, false}, {8.0, 0.0, -7.5, false}, {30.0, -2.5, 0.0, true}};
  o.vehicle.jerk_mps3 = 2.5;
  o.vehicle.vibration = 0.5;
  o.vehicle.road = 2.0;
  const json j = sim_options_to_json(o);
  EXPECT_EQ(j["vehicle"]["profile"], "rough");
  EXPECT_EQ(j["vehicle"]["mounting"], "longitudinal");
  const sim::SimOptions back = load_sim_options(j);
  EXPECT_EQ(sim_options_to_json(back), j);
  ASSERT_EQ(back.vehicle.segments.size(), 3u);
  EXPECT_EQ(back.vehicle.segments[1].yaw_rate_dps, -7.5);
  EXPECT_TRUE(back.vehicle.segments[2].stop);
  EXPECT_EQ(back.vehicle.profile, sim::DriveProfile::rough);
  EXPECT_EQ(back.vehicle.mounting, sim::Mounting::longitudinal);
  EXPECT_EQ(back.vehicle.road, 2.0);
  // Defaults: no driving, 150 s standstill, vertical axis.
  const sim::SimOptions d = load_sim_options(json::object());
  EXPECT_EQ(d.vehicle.profile, sim::DriveProfile::none);
  EXPECT_EQ(d.vehicle.standstill_s, 150.0);
  EXPECT_EQ(d.vehicle.mounting, sim::Mounting::vertical);
  EXPECT_FALSE(d.vehicle.drives());
}

TEST(SimConfig, DrivingErrorsNameThePointer) {
  EXPECT_EQ(load_error(R"({"vehicle": {"profile": "race"}})"),
            R"(/vehicle/profile: expected one of "none", "gentle", "drive", "rough", got "race")");
  EXPECT_EQ(load_error(R"({"vehicle": {"mounting": "up"}})").rfind("/vehicle/mounting: expected one of", 0), 0u);
  EXPECT_EQ(load_error(R"({"vehicle": {"standstill_s": -1}})").rfind("/vehicle/standstill_s: ", 0), 0u);
  EXPECT_EQ(load_error(R"({"vehicle": {"segments": [{"accel_mps2": 1}]}})"), "/vehicle/segments/0/duration_s: required");
  EXPECT_EQ(load_error(R"({"vehicle": {"segments": [{"duration_s": 5}, {"duration_s": -5}]}})")
                .rfind("/vehicle/segments/1/duration_s: ", 0),
            0u);
  EXPECT_EQ(load_error(R"({"vehicle": {"segments": [{"duration_s": 5, "speed": 3}]}})")
                .rfind("/vehicle/segments/0/speed: unknown key", 0),
            0u);
  EXPECT_EQ(load_error(R"({"vehicle": {"profile": "drive", "yaw_changes": [{"at_s": 10, "rate_dps": 1}]}})")
                .rfind("/vehicle/yaw_changes: only with profile", 0),
            0u);
  EXPECT_EQ(load_error(R"({"vehicle": {"segments": [{"duration_s": 5, "accel_mps2": 1, "stop": true}]}})"), "");
}

TEST(SimConfig, ValuesOverTheDefaultsAndScalarsForAllAxes) {
  const sim::SimOptions o = load_sim_options(parse_json_with_comments(R"({
    "sensor": { "rate_hz": 40,                       // the paper's rate
                "gyro": { "noise_density_dps_rthz": 0.01, "scale_error_ppm": [0, 0, 1000] } },
    "platform": { "rate_dps": -100, "ripple": [] },
    "reed": { "magnets": 2, "angle_error_deg": [0.5, -0.5] }
  })", "x.json"));
  EXPECT_EQ(o.sensor.rate_hz, 40.0);
  EXPECT_EQ(o.sensor.gyro.noise_density_dps_rthz, (std::array<double, 3>{0.01, 0.01, 0.01}));
  EXPECT_EQ(o.sensor.gyro.scale_error_ppm[2], 1000.0);
  EXPECT_EQ(o.sensor.gyro.turn_on_bias_dps[1], -0.177);  // untouched default
  EXPECT_EQ(o.platform.rate_dps, -100.0);
  EXPECT_TRUE(o.platform.ripple.empty());
  EXPECT_EQ(o.reed.magnets, 2);
}

TEST(SimConfig, ErrorsNameThePointer) {
  EXPECT_EQ(load_error(R"({"platform": {"rate_dps": "x"}})"), R"(/platform/rate_dps: expected number, got "x")");
  EXPECT_EQ(load_error(R"({"platform": {"rate": 1}})").rfind("/platform/rate: unknown key (known: locked_s,", 0), 0u);
  EXPECT_EQ(load_error(R"({"sensor": {"rate_hz": 0}})"), "/sensor/rate_hz: 0 is out of range (0, 10000]");
  EXPECT_EQ(load_error(R"({"sensor": {"gyro": {"turn_on_bias_dps": [1, 2]}}})"),
            "/sensor/gyro/turn_on_bias_dps: expected 3 numbers, got 2");
  EXPECT_EQ(load_error(R"({"reed": {"magnets": 17}})"), "/reed/magnets: 17 is out of range [1, 16]");
  EXPECT_EQ(load_error(R"({"reed": {"angle_error_deg": [0, 1]}})"),
            "/reed/angle_error_deg: needs one value per magnet (4) or none");
  EXPECT_EQ(load_error(R"({"reed": {"half_width_deg": 46}})"),
            "/reed/half_width_deg: closure windows of magnets 0 and 1 overlap");
  EXPECT_EQ(load_error(R"({"platform": {"changes": [{"at_s": 10, "rate_dps": 0}]}})"),
            "/platform/changes/0/at_s: must be at least 32 s (after the previous change and its ramp)");
  EXPECT_EQ(load_error(R"({"platform": {"changes": [{"rate_dps": 0}]}})"), "/platform/changes/0/at_s: required");
  EXPECT_EQ(load_error(R"({"platform": {"ripple": [{"harmonic": 1, "amplitude": 0.3}, {"harmonic": 2, "amplitude": 0.3}]}})"),
            "/platform/ripple: the amplitudes' sum must stay below 0.5");
  EXPECT_EQ(load_error(R"({"output": {"items": ["Acceleration", "Quaternion"]}})").rfind(
                R"(/output/items/1: expected one of "PacketCounter",)", 0),
            0u);
  EXPECT_EQ(load_error(R"({"output": {"items": ["Acceleration", "Acceleration"]}})"),
            R"(/output/items/1: "Acceleration" listed twice)");
  EXPECT_EQ(load_error(R"({"output": {"precision": "half"}})"),
            R"(/output/precision: expected one of "float32", "fp1220", "fp1632", "float64", got "half")");
  EXPECT_EQ(load_error(R"({"output": {"packet_counter_start": 65536}})"),
            "/output/packet_counter_start: 65536 is out of range [0, 65535]");
  EXPECT_EQ(load_error(R"({"output": {"frame_delay_us": 10000}})"),
            "/output/frame_delay_us: must be at least 0 and less than one sample interval (10000 us)");
  EXPECT_EQ(load_error(R"({"vehicle": {"earth_rate": 1}})"), "/vehicle/earth_rate: expected boolean, got 1");
  EXPECT_EQ(load_error(R"({"sensor": {"sampling": "average"}})"),
            R"(/sensor/sampling: expected one of "point", "mean", got "average")");
  EXPECT_EQ(load_error(R"({"sensor": {"deltav_frame": "mid"}})"),
            R"(/sensor/deltav_frame: expected one of "end", "start", got "mid")");
  EXPECT_EQ(load_error(R"({"sensor": {"internal_rate_hz": 400}})"),
            "/sensor/internal_rate_hz: 400 is out of range [800, 100000]");
  EXPECT_EQ(load_error(R"({"sensor": {"sampling": "mean", "rate_hz": 300}})"),
            "/sensor/internal_rate_hz: must be an integer multiple of sensor/rate_hz (300 Hz)");
  EXPECT_EQ(load_error(R"({"sensor": {"hr_delay_s": 0.01}})"),
            "/sensor/hr_delay_s: must be zero or positive and shorter than one output interval (0.01 s)");
  EXPECT_EQ(load_error(R"({"seed": -1})"), "/seed: expected unsigned integer, got -1");
  EXPECT_EQ(load_error("[1]"), "top level: expected object, got [1]");
}

TEST(SimConfig, SetOverridesOnTheEffectiveConfig) {
  json j = sim_options_to_json(load_sim_options(json::object()));
  ASSERT_TRUE(apply_set(j, "platform.rate_dps=100"));
  ASSERT_TRUE(apply_set(j, "sensor.rate_hz=40"));
  ASSERT_TRUE(apply_set(j, "platform.ripple.0.amplitude=0.05"));  // indexes the default list
  const sim::SimOptions o = load_sim_options(j);
  EXPECT_EQ(o.platform.rate_dps, 100.0);
  EXPECT_EQ(o.sensor.rate_hz, 40.0);
  EXPECT_EQ(o.platform.ripple[0].amplitude, 0.05);
  ASSERT_TRUE(apply_set(j, "platform.rate_dps=x"));
  EXPECT_THROW(load_sim_options(j), ConfigError);
}

TEST(SimConfig, ExampleFilesLoad) {
  const std::filesystem::path dir = std::filesystem::path(RIMU_SOURCE_DIR) / "config" / "examples";
  int loaded = 0;
  for (const char* name : {"sim-default.json", "sim-vertical.json", "sim-horizontal.json", "sim-static.json",
                           "sim-drive.json", "sim-drive-lateral.json", "sim-drive-longitudinal.json"}) {
    const auto text = read_text_file((dir / name).string());
    ASSERT_TRUE(text.has_value()) << name;
    sim::SimOptions o;
    ASSERT_NO_THROW(o = load_sim_options(parse_json_with_comments(*text, name))) << name;
    ++loaded;
    if (std::string(name) == "sim-default.json") {
      // The default file spells out exactly the defaults.
      EXPECT_EQ(sim_options_to_json(o), sim_options_to_json(sim::SimOptions{}));
    }
    if (std::string(name) == "sim-horizontal.json") {
      EXPECT_EQ(o.vehicle.attitude_deg[0], 90.0);
    }
    if (std::string(name) == "sim-static.json") {
      EXPECT_GE(o.platform.locked_s, o.duration_s);
    }
    if (std::string(name).rfind("sim-drive", 0) == 0) {
      EXPECT_EQ(o.vehicle.profile, sim::DriveProfile::drive) << name;
      const double start = o.platform.locked_s + o.platform.ramp_s + o.vehicle.standstill_s;
      EXPECT_GE(o.duration_s - start, 320.0) << name;  // at least 320 s of driving
    }
    if (std::string(name) == "sim-drive-lateral.json") {
      EXPECT_EQ(o.vehicle.mounting, sim::Mounting::lateral);
    }
    if (std::string(name) == "sim-drive-longitudinal.json") {
      EXPECT_EQ(o.vehicle.mounting, sim::Mounting::longitudinal);
    }
    if (std::string(name) != "sim-default.json") {
      EXPECT_EQ(o.platform.mount_tilt_deg, 0.25) << name;
      EXPECT_EQ(o.platform.lever_arm_m[0], 0.004) << name;
      EXPECT_EQ(o.sensor.gyro.scale_error_ppm[2], 1000.0) << name;
      // The paper's cases keep the triad of before issue 19 (its golden streams and tables).
      EXPECT_EQ(o.sensor.gyro.non_orthogonality_mrad, (std::array<double, 3>{})) << name;
      EXPECT_EQ(o.sensor.gyro.g_sensitivity_dps_per_g, (std::array<double, 9>{})) << name;
      EXPECT_EQ(o.sensor.acc.warmup_bias_mg, (std::array<double, 3>{})) << name;
    }
  }
  EXPECT_EQ(loaded, 7);
}

}  // namespace
}  // namespace rimu::config

namespace rimu::config {
namespace {

// Issue 19's triad keys: read, written, the g-sensitivity's three forms, errors with pointers.
TEST(SimConfig, ImperfectTriadKeysRoundTrip) {
  const sim::SimOptions o = load_sim_options(parse_json_with_comments(R"({"sensor":{
      "gyro":{"non_orthogonality_mrad":[0.1,0.2,0.3],"case_misalignment_mrad":0.5,
              "scale_asymmetry_ppm":[100,-100,0],"g_sensitivity_dps_per_g":[0.001,0.002,0.003],
              "warmup_bias_dps":0.02,"warmup_tau_s":[60,90,120]},
      "acc":{"non_orthogonality_mrad":0,"warmup_bias_mg":[1,2,3],"warmup_tau_s":200}}})",
                                                                         "t.json"));
  EXPECT_EQ(o.sensor.gyro.non_orthogonality_mrad, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(o.sensor.gyro.case_misalignment_mrad, (std::array<double, 3>{0.5, 0.5, 0.5}));
  EXPECT_EQ(o.sensor.gyro.g_sensitivity_dps_per_g,
            (std::array<double, 9>{0.001, 0, 0, 0, 0.002, 0, 0, 0, 0.003}));  // the diagonal
  EXPECT_EQ(o.sensor.gyro.warmup_tau_s[1], 90.0);
  EXPECT_EQ(o.sensor.acc.non_orthogonality_mrad, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(o.sensor.acc.warmup_bias_mg[2], 3.0);
  EXPECT_EQ(o.sensor.acc.warmup_tau_s[0], 200.0);
  const json j = sim_options_to_json(o);
  EXPECT_EQ(j["sensor"]["gyro"]["g_sensitivity_dps_per_g"].size(), 9u);
  EXPECT_EQ(sim_options_to_json(load_sim_options(j)), j);

  const sim::SimOptions one = load_sim_options(json::parse(R"({"sensor":{"gyro":{"g_sensitivity_dps_per_g":0.004}}})"));
  EXPECT_EQ(one.sensor.gyro.g_sensitivity_dps_per_g, (std::array<double, 9>{0.004, 0, 0, 0, 0.004, 0, 0, 0, 0.004}));
  const sim::SimOptions full = load_sim_options(json::parse(R"({"sensor":{"gyro":{"g_sensitivity_dps_per_g":[1,2,3,4,5,6,7,8,9]}}})"));
  EXPECT_EQ(full.sensor.gyro.g_sensitivity_dps_per_g[5], 6.0);

  EXPECT_NE(load_error(R"({"sensor":{"gyro":{"g_sensitivity_dps_per_g":[1,2]}}})").find("/sensor/gyro/g_sensitivity_dps_per_g"),
            std::string::npos);
  EXPECT_NE(load_error(R"({"sensor":{"acc":{"warmup_tau_s":0}}})").find("/sensor/acc/warmup_tau_s"), std::string::npos);
  EXPECT_NE(load_error(R"({"sensor":{"gyro":{"non_orthogonality_mrad":[1,2]}}})").find("/sensor/gyro/non_orthogonality_mrad"),
            std::string::npos);
}

}  // namespace
}  // namespace rimu::config
