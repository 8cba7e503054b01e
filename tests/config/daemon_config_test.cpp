// The rimud config schema: defaults as INTERFACES.md fixes them, and a clear error naming
// the JSON pointer for every bad rm / reed / site / bridge value.
#include "config/daemon_config.hpp"

#include <gtest/gtest.h>

#include "config/json_reader.hpp"

namespace rimu::config {
namespace {

DaemonConfig load_text(const std::string& text) { return load_daemon_config(parse_json_with_comments(text, "test.json")); }

TEST(DaemonConfig, DefaultsAreTheInterfaceValues) {
  const DaemonConfig c = load_text("{}");
  EXPECT_EQ(c.device.link.kind, transport::TransportKind::serial);
  EXPECT_EQ(c.device.link.serial.path, "/dev/ttyUSB0");
  EXPECT_EQ(c.device.link.serial.baud, 115200u);
  EXPECT_EQ(c.device.link.rfcomm.address, "00:11:22:33:44:55");
  EXPECT_EQ(c.device.link.rfcomm.channel, 1);
  EXPECT_EQ(c.device.link.tcp.host, "127.0.0.1");
  EXPECT_EQ(c.device.link.tcp.port, 4001);
  EXPECT_TRUE(c.device.session.configure);
  EXPECT_EQ(c.publish.control, "127.0.0.1:47830");
  EXPECT_EQ(c.publish.allow, (std::vector<std::string>{"127.0.0.0/8", "::1/128"}));
  EXPECT_EQ(c.publish.max_subscribers, 32u);
  EXPECT_TRUE(c.publish.destinations.empty());
  EXPECT_DOUBLE_EQ(c.publish.status_period_s, 1.0);
  EXPECT_EQ(c.record.directory, "");
  EXPECT_FALSE(c.rm.latitude_deg.has_value());
  EXPECT_EQ(c.reed.source, ReedSource::bridge);
  EXPECT_EQ(c.rm.magnets, 4);
  EXPECT_EQ(c.rm.index, IndexAcquisition::start);
  EXPECT_EQ(c.reed.bridge_mid, 241);
  EXPECT_EQ(c.stream.bridge_mid, 241);
  EXPECT_EQ(c.rm.mode, RmMode::increment);
  EXPECT_EQ(c.rm.points, 4);
  EXPECT_EQ(c.rm.bias, BiasMethod::harmonic);
  EXPECT_TRUE(c.rm.axial_calibration);
  EXPECT_TRUE(c.rm.magnet_calibration);
  EXPECT_EQ(c.rm.axial_acc_tilted, TiltedAxialAcc::next_start);
  EXPECT_EQ(load_text(R"({"rm":{"axial_acc_tilted":"now"}})").rm.axial_acc_tilted, TiltedAxialAcc::now);
  EXPECT_EQ(load_text(R"({"rm":{"axial_acc_tilted":"off"}})").rm.axial_acc_tilted, TiltedAxialAcc::off);
}

TEST(DaemonConfig, ReadsTheDocumentedExample) {
  const DaemonConfig c = load_text(R"({
    "device":  { "transport": "tcp", "tcp": { "host": "10.0.0.2", "port": 5000 }, "configure": false },
    "publish": { "destinations": ["239.1.2.3:47831"], "status_period_s": 0.5 },
    "site":    { "latitude_deg": 50.45, "axis_azimuth_deg": 180,    // Kyiv; axis to the south
                 "lever_arm_mm": { "x": 4, "y": -1.5 } },
    "reed": { "source": "gpio", "magnets": 8, "index": "wide", "bridge_mid": 242, "gpio": {"line": 17} },
    "rm":   { "mode": "paper", "points": 2, "bias": "mean", "axial_calibration": false,
              "magnet_calibration": false },
    "bridge": { "frame_delay_us": 120 }
  })");
  EXPECT_EQ(c.device.link.kind, transport::TransportKind::tcp);
  EXPECT_EQ(c.device.link.tcp.port, 5000);
  EXPECT_FALSE(c.device.session.configure);
  EXPECT_EQ(c.publish.destinations.size(), 1u);
  ASSERT_TRUE(c.rm.latitude_deg.has_value());
  EXPECT_DOUBLE_EQ(*c.rm.latitude_deg, 50.45);
  ASSERT_TRUE(c.rm.axis_azimuth_deg.has_value());
  EXPECT_DOUBLE_EQ(*c.rm.axis_azimuth_deg, 180.0);
  EXPECT_DOUBLE_EQ(c.rm.lever_arm_m.x(), 0.004) << "millimetres in the file, metres in RmOptions";
  EXPECT_DOUBLE_EQ(c.rm.lever_arm_m.y(), -0.0015);
  EXPECT_EQ(c.reed.source, ReedSource::gpio);
  EXPECT_EQ(c.reed.gpio.line, 17u);
  EXPECT_EQ(c.rm.magnets, 8);
  EXPECT_EQ(c.rm.index, IndexAcquisition::wide);
  EXPECT_EQ(c.stream.bridge_mid, 242);
  EXPECT_EQ(c.rm.mode, RmMode::paper);
  EXPECT_EQ(c.rm.points, 2);
  EXPECT_EQ(c.rm.bias, BiasMethod::mean);
  EXPECT_FALSE(c.rm.axial_calibration);
  EXPECT_FALSE(c.rm.magnet_calibration);
  EXPECT_DOUBLE_EQ(c.stream.frame_delay_us, 120.0);
}

TEST(DaemonConfig, DestinationsMayCarryImuRaw) {
  const DaemonConfig c = load_text(R"({"publish":{"destinations":["127.0.0.1:9"],"destination_streams":["imu_raw","event"]}})");
  EXPECT_EQ(c.publish.destination_streams, (std::vector<std::string>{"imu_raw", "event"}));
  EXPECT_TRUE(c.publish.validate()) << c.publish.validate().error().text();
}

TEST(DaemonConfig, EffectiveConfigRoundTrips) {
  const DaemonConfig a = load_text(R"({"rm":{"mode":"continuous","points":1},"reed":{"magnets":6,"debounce_ms":2}})");
  const nlohmann::json j = daemon_config_to_json(a);
  const DaemonConfig b = load_daemon_config(j);
  EXPECT_EQ(daemon_config_to_json(b), j);
  EXPECT_EQ(j["rm"]["mode"], "continuous");
  EXPECT_EQ(j["reed"]["magnets"], 6);
}

TEST(DaemonConfig, SamplingAndInertial) {
  const DaemonConfig d = load_text("{}");
  EXPECT_EQ(d.device.inertial, xbus::InertialInput::rates);
  EXPECT_EQ(d.rm.sampling, Sampling::mean);  // the MTi-1 as it samples (INTERFACES.md)
  EXPECT_EQ(d.rm.hr_delay_s, 0.0);
  EXPECT_EQ(d.stream.deltav_frame, xbus::DeltaVFrame::end);
  EXPECT_EQ(d.stream.inertial, xbus::InertialInput::rates);
  EXPECT_DOUBLE_EQ(d.stream.nominal_interval_s, 0.01);
  EXPECT_EQ(load_text(R"({"sensor":{"sampling":"point"}})").rm.sampling, Sampling::point);
  const DaemonConfig inc = load_text(
      R"({"device":{"inertial":"increments","output_rate_hz":200},"sensor":{"deltav_frame":"start","hr_delay_s":0.002}})");
  EXPECT_EQ(inc.device.inertial, xbus::InertialInput::increments);
  EXPECT_EQ(inc.stream.inertial, xbus::InertialInput::increments);
  EXPECT_EQ(inc.stream.deltav_frame, xbus::DeltaVFrame::start);
  EXPECT_DOUBLE_EQ(inc.rm.hr_delay_s, 0.002);
  EXPECT_DOUBLE_EQ(inc.stream.nominal_interval_s, 0.005);
  // sensor.sampling says what Acceleration / RateOfTurn are; increments are their own kind,
  // so "point" with increments is a valid config (it matters when a frame lacks them).
  EXPECT_EQ(load_text(R"({"device":{"inertial":"increments"},"sensor":{"sampling":"point"}})").rm.sampling,
            Sampling::point);
  // The effective config (--check-config) holds every key, and reads back the same.
  const nlohmann::json j = daemon_config_to_json(inc);
  EXPECT_EQ(j["device"]["inertial"], "increments");
  EXPECT_EQ(j["sensor"]["sampling"], "mean");
  EXPECT_EQ(j["sensor"]["deltav_frame"], "start");
  EXPECT_EQ(daemon_config_to_json(load_daemon_config(j)), j);
  EXPECT_EQ(daemon_config_to_json(d)["sensor"]["sampling"], "mean");
  EXPECT_EQ(daemon_config_to_json(d)["sensor"]["deltav_frame"], "end");
  EXPECT_EQ(daemon_config_to_json(d)["device"]["inertial"], "rates");
}

TEST(DaemonConfig, WhatASampleIsNeedsARestart) {
  const DaemonConfig d = load_text("{}");
  const DaemonConfig inc = load_text(R"({"device":{"inertial":"increments","output_rate_hz":200},"sensor":{"sampling":"point"}})");
  EXPECT_EQ(restart_required_changes(d, inc),
            (std::vector<std::string>{"/device/inertial", "/device/output_rate_hz", "/sensor/sampling"}));
  const DaemonConfig frame = load_text(R"({"sensor":{"deltav_frame":"start","hr_delay_s":0.001}})");
  EXPECT_EQ(restart_required_changes(d, frame),
            (std::vector<std::string>{"/sensor/deltav_frame", "/sensor/hr_delay_s"}));
}

struct BadCase {
  const char* doc;
  const char* pointer;
};

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, NamesThePointer) {
  const BadCase& c = GetParam();
  try {
    load_text(c.doc);
    FAIL() << "accepted: " << c.doc;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer, c.pointer) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.pointer), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    RmReedSiteBridge, BadConfig,
    ::testing::Values(
        BadCase{R"({"rm":{"mode":"fast"}})", "/rm/mode"},
        BadCase{R"({"rm":{"mode":3}})", "/rm/mode"},
        BadCase{R"({"rm":{"points":3}})", "/rm/points"},
        BadCase{R"({"rm":{"points":8}})", "/rm/points"},
        BadCase{R"({"rm":{"points":"4"}})", "/rm/points"},
        BadCase{R"({"rm":{"bias":"median"}})", "/rm/bias"},
        BadCase{R"({"rm":{"axial_calibration":"yes"}})", "/rm/axial_calibration"},
        BadCase{R"({"rm":{"magnet_calibration":1}})", "/rm/magnet_calibration"},
        BadCase{R"({"rm":{"axial_acc_tilted":true}})", "/rm/axial_acc_tilted"},
        BadCase{R"({"rm":{"axial_acc_tilted":"later"}})", "/rm/axial_acc_tilted"},
        BadCase{R"({"rm":{"moed":"paper"}})", "/rm/moed"},
        BadCase{R"({"rm":[]})", "/rm"},
        BadCase{R"({"reed":{"source":"usb"}})", "/reed/source"},
        BadCase{R"({"reed":{"magnets":1}})", "/reed/magnets"},
        BadCase{R"({"reed":{"magnets":4.5}})", "/reed/magnets"},
        BadCase{R"({"reed":{"magnets":6},"rm":{"points":4}})", "/reed/magnets"},
        BadCase{R"({"reed":{"index":"middle"}})", "/reed/index"},
        BadCase{R"({"reed":{"bridge_mid":256}})", "/reed/bridge_mid"},
        BadCase{R"({"reed":{"bridge_mid":-1}})", "/reed/bridge_mid"},
        BadCase{R"({"reed":{"debounce_ms":-1}})", "/reed/debounce_ms"},
        BadCase{R"({"reed":{"gpio":{"line":"7"}}})", "/reed/gpio/line"},
        BadCase{R"({"reed":{"modem":{"line":"rts"}}})", "/reed/modem/line"},
        BadCase{R"({"site":{"latitude_deg":91}})", "/site/latitude_deg"},
        BadCase{R"({"site":{"latitude_deg":"north"}})", "/site/latitude_deg"},
        BadCase{R"({"site":{"axis_azimuth_deg":400}})", "/site/axis_azimuth_deg"},
        BadCase{R"({"site":{"lever_arm_mm":{"y":2000}}})", "/site/lever_arm_mm/y"},
        BadCase{R"({"site":{"lever_arm_mm":{"z":4}}})", "/site/lever_arm_mm/z"},
        BadCase{R"({"site":{"longitude_deg":30}})", "/site/longitude_deg"},
        BadCase{R"({"bridge":{"frame_delay_us":"0"}})", "/bridge/frame_delay_us"},
        BadCase{R"({"device":{"transport":"usb"}})", "/device/transport"},
        BadCase{R"({"device":{"tcp":{"port":70000}}})", "/device/tcp/port"},
        BadCase{R"({"device":{"rfcomm":{"channel":0}}})", "/device/rfcomm/channel"},
        BadCase{R"({"device":{"inertial":"deltas"}})", "/device/inertial"},
        BadCase{R"({"device":{"inertial":true}})", "/device/inertial"},
        BadCase{R"({"sensor":{"sampling":"average"}})", "/sensor/sampling"},
        BadCase{R"({"sensor":{"hr_delay_s":0.5}})", "/sensor/hr_delay_s"},
        BadCase{R"({"sensor":{"deltav_frame":"middle"}})", "/sensor/deltav_frame"},
        BadCase{R"({"device":{"inertial":"increments","high_rate":true}})", "/device/inertial"},
        BadCase{R"({"publish":{"max_subscribers":-3}})", "/publish/max_subscribers"},
        BadCase{R"({"publish":{"max_leases_per_host":0}})", "/publish/max_leases_per_host"},
        BadCase{R"({"publish":{"max_leases_per_host":2000}})", "/publish/max_leases_per_host"},
        BadCase{R"({"publish":{"host_request_rate_per_s":0}})", "/publish/host_request_rate_per_s"},
        BadCase{R"({"publish":{"allow":"127.0.0.1"}})", "/publish/allow"},
        BadCase{R"({"publish":{"destination_streams":["imu","gps"]}})", "/publish/destination_streams/1"},
        BadCase{R"({"realtime":{"priority":120}})", "/realtime/priority"},
        BadCase{R"({"log":{"level":"loud"}})", "/log/level"},
        BadCase{R"({"extra":{}})", "/extra"}));

// What a start used to find only when it got there (PublishSettings, DeviceLink): the
// loader runs the same checks, so --check-config finds them too (INTERFACES.md).
INSTANTIATE_TEST_SUITE_P(
    StartChecks, BadConfig,
    ::testing::Values(
        BadCase{R"({"publish":{"control":"nowhere"}})", "/publish/control"},
        BadCase{R"({"publish":{"control":"localhost:99999"}})", "/publish/control"},
        BadCase{R"({"publish":{"control":"300.1.1.1:47830"}})", "/publish/control"},
        BadCase{R"({"publish":{"control":"[nowhere]:47830"}})", "/publish/control"},
        BadCase{R"({"publish":{"control":""}})", "/publish/control"},
        BadCase{R"({"publish":{"destinations":["127.0.0.1:9","nowhere"]}})", "/publish/destinations/1"},
        BadCase{R"({"publish":{"destinations":["127.0.0.1:0"]}})", "/publish/destinations/0"},
        BadCase{R"({"publish":{"allow":["127.0.0.0/8","/99"]}})", "/publish/allow/1"},
        BadCase{R"({"publish":{"allow":["10.0.0.0/33"]}})", "/publish/allow/0"},
        BadCase{R"({"device":{"output_rate_hz":100.5}})", "/device/output_rate_hz"},
        BadCase{R"({"device":{"high_rate":true,"high_rate_hz":400.5}})", "/device/high_rate_hz"},
        BadCase{R"({"device":{"set_baud":12345}})", "/device/set_baud"},
        BadCase{R"({"device":{"backoff_initial_s":5,"backoff_max_s":1}})", "/device/backoff_max_s"},
        BadCase{R"({"device":{"serial":{"baud":1234}}})", "/device/serial/baud"},
        BadCase{R"({"device":{"transport":"rfcomm","rfcomm":{"address":"00:11"}}})", "/device/rfcomm/address"}));

TEST(DaemonConfig, StartChecksAreNotTheWorlds) {
  // Names are resolved at the start, not by the loader; a fractional rate is fine when
  // rimud does not configure the device.
  EXPECT_NO_THROW(load_text(R"({"publish":{"control":"no.such.host.invalid:47830","destinations":["localhost:9"]}})"));
  EXPECT_NO_THROW(load_text(R"({"device":{"configure":false,"output_rate_hz":100.5}})"));
  EXPECT_NO_THROW(load_text(R"({"publish":{"control":"[::1]:47830","allow":["10.0.0.1","::/0"]}})"));
}

TEST(DaemonConfig, SyntaxErrorsSayWhere) {
  try {
    load_text("{\n  \"rm\": { \"mode\": \"paper\", }\n}");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.json:2"), std::string::npos) << e.what();
  }
}

TEST(DaemonConfig, ReloadReportsWhatNeedsARestart) {
  const DaemonConfig a = load_text("{}");
  const DaemonConfig b = load_text(R"({"publish":{"destinations":["127.0.0.1:9"]},"rm":{"mode":"paper"},"log":{"level":"debug"}})");
  const std::vector<std::string> r = restart_required_changes(a, b);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], "/rm/mode");
  EXPECT_TRUE(restart_required_changes(a, a).empty());
}

}  // namespace
}  // namespace rimu::config
