// Where a section's validate() error points in the file: the key that holds the member at
// fault, found in the one description (schema::Locator), in the file's names and units —
// for every RmOptions failure, the device's driver structs and the publish lists.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "config/schema.hpp"

namespace rimu::config {
namespace {

using std::chrono::milliseconds;

struct PointerCase {
  const char* pointer;                   ///< the key the error names
  std::function<void(DaemonConfig&)> set;  ///< makes one check fail (as only code can)
};

/// The pointer validate_daemon_config names for `c`, or "" when it accepts it.
std::string reported_pointer(const DaemonConfig& c) {
  try {
    validate_daemon_config(c);
  } catch (const ConfigError& e) {
    return e.pointer;
  }
  return "";
}

void expect_pointers(const std::vector<PointerCase>& cases) {
  ASSERT_EQ(reported_pointer(DaemonConfig{}), "");
  for (const PointerCase& k : cases) {
    DaemonConfig c;
    k.set(c);
    EXPECT_EQ(reported_pointer(c), k.pointer) << k.pointer;
  }
}

// Every bad RmOptions value validate_daemon_config finds in a config made in code: a key's
// range by the schema (the file's names and units), the rules across fields and the tuning
// constants without a key by RmOptions::validate(), the key of its member wherever the file
// keeps it (reed, site, sensor: other sections, other units), else its name under /rm.
TEST(ConfigPointer, EveryRmOptionsFailureNamesTheFilesKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_pointers({
      {"/rm/mode", [](DaemonConfig& c) { c.rm.mode = static_cast<RmMode>(7); }},
      {"/rm/points", [](DaemonConfig& c) { c.rm.points = 0; }},
      {"/rm/points", [](DaemonConfig& c) { c.rm.points = 3; }},
      {"/rm/passthrough_period_s", [](DaemonConfig& c) { c.rm.passthrough_period_s = 0.0; }},
      {"/rm/axial_bias_margin_s", [](DaemonConfig& c) { c.rm.axial_bias_margin_s = -0.1; }},
      {"/rm/axial_bias_margin_s", [=](DaemonConfig& c) { c.rm.axial_bias_margin_s = nan; }},
      {"/rm/coupling_revs", [](DaemonConfig& c) { c.rm.coupling_revs = 100001; }},
      {"/rm/axial_acc_max_tilt_deg", [](DaemonConfig& c) { c.rm.axial_acc_max_tilt_deg = 81.0; }},
      {"/rm/axial_acc_max_change", [](DaemonConfig& c) { c.rm.axial_acc_max_change = -1.0; }},
      {"/rm/in_plane_scale_max_elevation_deg", [](DaemonConfig& c) { c.rm.in_plane_scale_max_elevation_deg = 11.0; }},
      {"/reed/magnets", [](DaemonConfig& c) { c.rm.magnets = 1; }},
      {"/site/height_m", [](DaemonConfig& c) { c.rm.height_m = 30000.0; }},
      {"/sensor/hr_delay_s", [](DaemonConfig& c) { c.rm.hr_delay_s = -0.01; }},
      {"/sensor/gyro/bias_instability_dph", [](DaemonConfig& c) { c.rm.gyro_bias_instability = -1.0; }},
      {"/sensor/gyro/bias_corr_time_s", [](DaemonConfig& c) { c.rm.gyro_bias_corr_time_s = 0.0; }},
      {"/sensor/gyro/turn_on_bias_spread_dps", [](DaemonConfig& c) { c.rm.gyro_bias_spread = 10.0; }},
      {"/sensor/acc/bias_instability_mg", [](DaemonConfig& c) { c.rm.acc_bias_instability = 11.0; }},
      {"/sensor/acc/bias_corr_time_s", [](DaemonConfig& c) { c.rm.acc_bias_corr_time_s = 2e7; }},
      {"/sensor/acc/turn_on_bias_spread_mg", [](DaemonConfig& c) { c.rm.acc_bias_spread = 200.0; }},
      {"/rm/bias", [](DaemonConfig& c) { c.rm.bias = static_cast<BiasMethod>(9); }},
      {"/rm/passthrough_period_s", [=](DaemonConfig& c) { c.rm.passthrough_period_s = nan; }},
      {"/rm/axial_bias_window_s", [](DaemonConfig& c) { c.rm.axial_bias_window_s = -1.0; }},
      {"/rm/axial_bias_margin_s", [](DaemonConfig& c) { c.rm.axial_bias_margin_s = 6.0; }},
      {"/rm/axial_bias_min_s", [](DaemonConfig& c) { c.rm.axial_bias_min_s = 80.0; }},  // no key
      {"/rm/axial_scale_revs", [](DaemonConfig& c) { c.rm.axial_scale_revs = 0; }},
      {"/rm/coupling", [](DaemonConfig& c) { c.rm.coupling = static_cast<CouplingMethod>(5); }},
      {"/rm/coupling_revs", [](DaemonConfig& c) { c.rm.coupling_revs = 0; }},
      {"/rm/coupling_lock_revs", [](DaemonConfig& c) { c.rm.coupling_lock_revs = 0; }},
      {"/rm/bias_revs", [](DaemonConfig& c) { c.rm.bias_revs = 0; }},
      {"/sensor/gyro/noise_density_dps_rthz", [](DaemonConfig& c) { c.rm.gyro_noise_density = 2.0; }},
      {"/sensor/acc/noise_density_ug_rthz", [](DaemonConfig& c) { c.rm.acc_noise_density = 0.0; }},
      {"/rm/standstill_revs", [](DaemonConfig& c) { c.rm.standstill_revs = 0.1; }},
      {"/rm/vibration_sigmas", [](DaemonConfig& c) { c.rm.vibration_sigmas = 0.5; }},
      {"/rm/still_rate_rad_s", [](DaemonConfig& c) { c.rm.still_rate_rad_s = 2.0; }},
      {"/rm/still_force_m_s2", [](DaemonConfig& c) { c.rm.still_force_m_s2 = 0.0; }},
      {"/rm/rough_ratio", [](DaemonConfig& c) { c.rm.rough_ratio = 1.0; }},
      {"/rm/axial_zupt_window_s", [](DaemonConfig& c) { c.rm.axial_zupt_window_s = 0.5; }},
      {"/rm/axial_zupt_max_rad_s", [](DaemonConfig& c) { c.rm.axial_zupt_max_rad_s = 2.0; }},
      {"/rm/vertical_tolerance_deg", [](DaemonConfig& c) { c.rm.vertical_tolerance_deg = 60.0; }},
      {"/reed/magnets", [](DaemonConfig& c) { c.rm.magnets = 6; }},  // cross-field: a multiple of points
      {"/reed/magnets", [](DaemonConfig& c) { c.rm.magnets = 17; }},
      {"/reed/index", [](DaemonConfig& c) { c.rm.index = static_cast<IndexAcquisition>(3); }},
      {"/reed/debounce_ms", [](DaemonConfig& c) { c.rm.debounce_s = 0.5; }},  // seconds in the struct
      {"/reed/debounce_ms", [](DaemonConfig& c) { c.rm.debounce_s = -0.001; }},
      {"/reed/stall_factor", [](DaemonConfig& c) { c.rm.stall_factor = 1.0; }},
      {"/reed/index_tolerance", [](DaemonConfig& c) { c.rm.index_tolerance = 0.5; }},
      {"/reed/wide_ratio", [](DaemonConfig& c) { c.rm.wide_ratio = 1.0; }},
      {"/rm/min_width_ratio", [](DaemonConfig& c) { c.rm.min_width_ratio = 1.0; }},
      {"/rm/motion_threshold_rad_s", [](DaemonConfig& c) { c.rm.motion_threshold_rad_s = 0.0; }},
      {"/rm/stop_s", [](DaemonConfig& c) { c.rm.stop_s = -1.0; }},
      {"/rm/gap_factor", [](DaemonConfig& c) { c.rm.gap_factor = 1.0; }},
      {"/rm/max_sample_rate_hz", [](DaemonConfig& c) { c.rm.max_sample_rate_hz = 0.0; }},
      {"/rm/max_rev_period_s", [](DaemonConfig& c) { c.rm.max_rev_period_s = 0.0; }},
      {"/rm/max_rev_period_s", [](DaemonConfig& c) {  // cross-field: the buffer's size
         c.rm.max_sample_rate_hz = 10000;
         c.rm.max_rev_period_s = 100;
       }},
      {"/site/latitude_deg", [](DaemonConfig& c) { c.rm.latitude_deg = 91.0; }},
      {"/site/axis_azimuth_deg", [=](DaemonConfig& c) { c.rm.axis_azimuth_deg = nan; }},
      {"/site/lever_arm_mm/x", [=](DaemonConfig& c) { c.rm.lever_arm_m.x() = nan; }},
      {"/site/lever_arm_mm/y", [=](DaemonConfig& c) { c.rm.lever_arm_m.y() = 2.0; }},
  });
}

// The driver structs held as they are (transport, session, backoff): their members' keys,
// in the file's names and units (seconds, not the struct's milliseconds).
TEST(ConfigPointer, DeviceDriverFieldsNameTheFilesKeys) {
  using transport::TransportKind;
  expect_pointers({
      {"/device/serial/baud", [](DaemonConfig& c) { c.device.link.serial.baud = 1234; }},
      {"/device/serial/path", [](DaemonConfig& c) { c.device.link.serial.path.clear(); }},
      {"/device/tcp/host", [](DaemonConfig& c) {
         c.device.link.kind = TransportKind::tcp;
         c.device.link.tcp.host.clear();
       }},
      {"/device/tcp/connect_timeout_ms", [](DaemonConfig& c) {
         c.device.link.kind = TransportKind::tcp;
         c.device.link.tcp.connect_timeout = milliseconds(0);
       }},
      {"/device/rfcomm/channel", [](DaemonConfig& c) {
         c.device.link.kind = TransportKind::rfcomm;
         c.device.link.rfcomm.channel = 31;
       }},
      {"/device/output_rate_hz", [](DaemonConfig& c) { c.device.output_rate_hz = 100.5; }},
      {"/device/high_rate_hz", [](DaemonConfig& c) {
         c.device.high_rate = true;
         c.device.high_rate_hz = 0.0;
       }},
      {"/device/set_baud", [](DaemonConfig& c) { c.device.session.set_baud = 12345; }},
      {"/device/step_timeout_s", [](DaemonConfig& c) { c.device.session.step_timeout = milliseconds(0); }},
      {"/device/step_retries", [](DaemonConfig& c) { c.device.session.step_tries = 0; }},
      {"/device/backoff_max_s", [](DaemonConfig& c) { c.device.backoff.max = milliseconds(100); }},
      {"/device/backoff_initial_s", [](DaemonConfig& c) {
         c.device.backoff.initial = milliseconds(-1);
         c.device.backoff.max = milliseconds(-1);
       }},
      // A member the file has no key for: its path below the section.
      {"/device/backoff/factor", [](DaemonConfig& c) { c.device.backoff.factor = 0.5; }},
      {"/publish/allow/1", [](DaemonConfig& c) { c.publish.allow = {"10.0.0.0/8", "/99"}; }},
      {"/publish/destinations/0", [](DaemonConfig& c) { c.publish.destinations = {"nowhere"}; }},
  });
}

TEST(ConfigPointer, MessagesKeepTheFilesWords) {
  DaemonConfig c;
  c.device.backoff.max = milliseconds(100);
  try {
    validate_daemon_config(c);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/device/backoff_max_s: must not be below backoff_initial_s");
  }
}

// The device keys map onto the driver structs and back: the file's values (seconds, a
// tries count, 0 retries for forever) print as they were given.
TEST(ConfigPointer, DeviceKeysKeepTheirValuesAndUnits) {
  const nlohmann::json device = nlohmann::json::parse(R"({"configure": false, "set_baud": 921600,
      "step_timeout_s": 0.25, "step_retries": 5, "retries": 7, "backoff_initial_s": 0.1, "backoff_max_s": 2.5})");
  const DaemonConfig c = load_daemon_config({{"device", device}});
  EXPECT_FALSE(c.device.session.configure);
  EXPECT_EQ(c.device.session.set_baud, 921600u);
  EXPECT_EQ(c.device.session.step_timeout.count(), 250);
  EXPECT_EQ(c.device.session.step_tries, 5);
  ASSERT_TRUE(c.device.backoff.max_retries);
  EXPECT_EQ(*c.device.backoff.max_retries, 7u);
  EXPECT_EQ(c.device.backoff.initial.count(), 100);
  EXPECT_EQ(c.device.backoff.max.count(), 2500);
  const nlohmann::json printed = daemon_config_to_json(c)["device"];
  for (auto it = device.begin(); it != device.end(); ++it) EXPECT_EQ(printed[it.key()], it.value()) << it.key();

  const nlohmann::json defaults = daemon_config_to_json(DaemonConfig{})["device"];
  EXPECT_EQ(defaults["configure"], true);
  EXPECT_EQ(defaults["set_baud"], 0);
  EXPECT_EQ(defaults["step_timeout_s"], 1.0);
  EXPECT_EQ(defaults["step_retries"], 3);
  EXPECT_EQ(defaults["retries"], 0);  // forever
  EXPECT_EQ(defaults["backoff_initial_s"], 0.5);
  EXPECT_EQ(defaults["backoff_max_s"], 10.0);
  EXPECT_FALSE(DaemonConfig{}.device.backoff.max_retries);
  // 0 tries in the file is one try (the request is sent once), as before.
  EXPECT_EQ(load_daemon_config(nlohmann::json::parse(R"({"device": {"step_retries": 0}})")).device.session.step_tries, 1);
}

// The Locator finds a member by its address in a description, nested objects included.
TEST(ConfigPointer, LocatorFindsAMemberByItsAddress) {
  struct Options {
    double a = 0;
    struct {
      int b = 0;
    } inner;
  } o;
  const auto describe = [&](auto& v) {
    v.number("a_s", o.a, NumberRange::any());
    v.object("inner", [&](auto& s) { s.integer("b_count", o.inner.b, 0, 10); });
  };
  schema::Locator a(&o.a);
  describe(a);
  EXPECT_EQ(a.found().value_or(""), "/a_s");
  schema::Locator b(&o.inner.b);
  describe(b);
  EXPECT_EQ(b.found().value_or(""), "/inner/b_count");
  const int elsewhere = 0;
  schema::Locator none(&elsewhere);
  describe(none);
  EXPECT_FALSE(none.found());
}

}  // namespace
}  // namespace rimu::config
