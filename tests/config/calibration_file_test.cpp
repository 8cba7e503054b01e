// calibration.json: round trip, and corrupt or foreign files reported, never applied.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "config/calibration_file.hpp"
#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "core/units.hpp"

namespace rimu::config {
namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char tmpl[] = "/tmp/rimu-cal-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  void write(const std::string& text) const { std::ofstream(path / calibration_file_name) << text; }
};

InstallationCalibration learned() {
  InstallationCalibration c;
  c.magnets = 4;
  for (int k = 0; k < 4; ++k) c.magnet_angles[static_cast<std::size_t>(k)] = k * std::numbers::pi / 2 + 0.001 * k;
  c.magnet_revs = 40;
  c.axial_scale = 0.00099;
  c.axial_scale_revs = 8;
  c.gyr_coupling = {0.0044, -0.0021};
  c.coupling_revs = 32;
  c.g_sensitivity = Eigen::Vector2d(0.0012, -0.0007) / (rad_to_deg * standard_gravity);
  c.g_sensitivity_s = {310.0, 290.0};
  c.in_plane_scale = -6.4e-4;
  c.in_plane_scale_s = 75.0;
  for (std::size_t i = 0; i < InstallationCalibration::profile_terms; ++i)
    c.rate_profile[i] = 0.001 * static_cast<double>(i + 1) * (i % 2 ? -1.0 : 1.0);
  c.profile_revs = 12;
  return c;
}

TEST(CalibrationFile, SavedConstantsReadBackTheSame) {
  TempDir d;
  ASSERT_EQ(save_calibration(d.path, learned()), "");
  const CalibrationLoad l = load_calibration(d.path, 4);
  ASSERT_TRUE(l.calibration) << l.problem;
  EXPECT_TRUE(l.present);
  const InstallationCalibration& c = *l.calibration;
  EXPECT_EQ(c.magnet_revs, 40);
  EXPECT_NEAR(c.magnet_angles[3], 3 * std::numbers::pi / 2 + 0.003, 1e-12);
  EXPECT_NEAR(c.axial_scale, 0.00099, 1e-15);
  EXPECT_NEAR(c.gyr_coupling.y(), -0.0021, 1e-15);
  EXPECT_EQ(c.coupling_revs, 32);
  EXPECT_NEAR(c.g_sensitivity.x() * rad_to_deg * standard_gravity, 0.0012, 1e-15);
  EXPECT_NEAR(c.g_sensitivity.y() * rad_to_deg * standard_gravity, -0.0007, 1e-15);
  EXPECT_EQ(c.g_sensitivity_s, Eigen::Vector2d(310.0, 290.0));
  EXPECT_NEAR(c.in_plane_scale, -6.4e-4, 1e-18);
  EXPECT_EQ(c.in_plane_scale_s, 75.0);
  EXPECT_EQ(c.rate_profile, learned().rate_profile);  // all eight harmonics
  EXPECT_EQ(c.profile_revs, 12);
  EXPECT_FALSE(std::filesystem::exists(d.path / (std::string(calibration_file_name) + ".tmp")));
}

TEST(CalibrationFile, AProfileOfThreeHarmonicsFromAnOlderFileLoadsWithTheRestZero) {
  nlohmann::json j = calibration_to_json(learned());
  j["rate_profile"] = {0.01, -0.02, 0.003, 0.0, 0.0, 0.001};
  TempDir d;
  d.write(j.dump());
  const CalibrationLoad l = load_calibration(d.path, 4);
  ASSERT_TRUE(l.calibration) << l.problem;
  const auto& p = l.calibration->rate_profile;
  EXPECT_EQ(p[1], -0.02);
  EXPECT_EQ(p[5], 0.001);
  for (std::size_t i = 6; i < InstallationCalibration::profile_terms; ++i) EXPECT_EQ(p[i], 0.0) << i;
}

TEST(CalibrationFile, AbsentIsNoProblem) {
  TempDir d;
  const CalibrationLoad l = load_calibration(d.path, 4);
  EXPECT_FALSE(l.present);
  EXPECT_FALSE(l.calibration);
  EXPECT_EQ(l.problem, "");
}

TEST(CalibrationFile, CorruptOrForeignFilesAreReportedAndIgnored) {
  const std::string good = calibration_to_json(learned()).dump();
  auto patched = [&](const nlohmann::json& patch) {
    nlohmann::json j = nlohmann::json::parse(good);
    j.merge_patch(patch);
    return j.dump();
  };
  const struct {
    std::string text, expect;
  } cases[] = {
      {"{\"format\":\"rimu-calibration\",", "calibration.json"},          // cut short
      {"", "calibration.json"},                                            // empty
      {"[1,2,3]", ""},                                                     // not an object
      {"{\"format\":\"other\",\"version\":1}", "/format"},                  // foreign
      {patched({{"version", 2}}), "/version"},
      {patched({{"axial_scale", 0.5}}), "/axial_scale"},
      {patched({{"gyr_coupling", {1, "x"}}}), "/gyr_coupling"},
      {patched({{"extra", 1}}), "/extra"},
      {patched({{"rate_profile", {0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}}}), "/rate_profile"},  // 8 terms
      {patched({{"rate_profile", {0.01, 0.0, 0.0}}}), "/rate_profile"},
      {patched({{"rate_profile", {0.6, 0.0, 0.0, 0.0, 0.0, 0.0}}}), "/rate_profile"},
      {patched({{"gyro_g_sensitivity_dps_per_g", {0.2, 0.0}}}), "/gyro_g_sensitivity_dps_per_g"},
      {patched({{"gyro_g_sensitivity_s", {-1.0, 0.0}}}), "/gyro_g_sensitivity_s"},
      {patched({{"in_plane_scale", 0.02}}), "/in_plane_scale"},
      {patched({{"in_plane_scale_s", -5.0}}), "/in_plane_scale_s"},
      {patched({{"magnet_angles_deg", {0, 90, 180}}}), "/magnet_angles_deg"},
      {patched({{"magnet_angles_deg", {0, 130, 180, 270}}}), "magnet_angles/1"},
      {patched({{"magnets", 8}, {"magnet_angles_deg", {0, 45, 90, 135, 180, 225, 270, 315}}}),
       "magnets"},
  };
  for (const auto& c : cases) {
    TempDir d;
    d.write(c.text);
    const CalibrationLoad l = load_calibration(d.path, 4);
    EXPECT_TRUE(l.present);
    EXPECT_FALSE(l.calibration) << c.text;
    EXPECT_NE(l.problem.find("(ignored)"), std::string::npos) << l.problem;
    EXPECT_NE(l.problem.find(c.expect), std::string::npos) << l.problem << " for " << c.text;
  }
}

TEST(CalibrationFile, UnwritableDirectorySaysWhat) {
  const std::string err = save_calibration("/nonexistent/rimu-state", learned());
  EXPECT_NE(err.find("cannot write /nonexistent/rimu-state/calibration.json.tmp"), std::string::npos) << err;
}

TEST(DaemonConfig, SensorAndStateSections) {
  const DaemonConfig c = load_daemon_config(nlohmann::json::parse(
      R"({"sensor":{"gyro":{"noise_density_dps_rthz":0.01},"acc":{"noise_density_ug_rthz":200}},
          "state":{"directory":"/var/lib/rimu/x"},"rm":{"axial_zupt":false,"bias_revs":4}})"));
  EXPECT_TRUE(c.rm.g_sensitivity);
  EXPECT_NEAR(c.rm.gyro_g_sensitivity_spread, 0.001 * deg_to_rad / standard_gravity, 1e-12);
  const DaemonConfig g = load_daemon_config(nlohmann::json::parse(
      R"({"sensor":{"gyro":{"g_sensitivity_spread_dps_per_g":0.003}},"rm":{"g_sensitivity":false}})"));
  EXPECT_FALSE(g.rm.g_sensitivity);
  EXPECT_NEAR(g.rm.gyro_g_sensitivity_spread, 0.003 * deg_to_rad / standard_gravity, 1e-15);
  EXPECT_NEAR(c.rm.gyro_noise_density, 0.01 * deg_to_rad, 1e-15);
  EXPECT_NEAR(c.rm.acc_noise_density, 200 * micro_g, 1e-15);
  ASSERT_TRUE(c.state.directory);
  EXPECT_EQ(*c.state.directory, "/var/lib/rimu/x");
  EXPECT_FALSE(c.rm.axial_zupt);
  EXPECT_EQ(c.rm.bias_revs, 4);
  const nlohmann::json j = daemon_config_to_json(c);
  EXPECT_NEAR(j["sensor"]["gyro"]["noise_density_dps_rthz"].get<double>(), 0.01, 1e-12);
  EXPECT_EQ(j["state"]["directory"], "/var/lib/rimu/x");
  EXPECT_EQ(load_daemon_config(j).rm.bias_revs, 4);
  EXPECT_FALSE(load_daemon_config(nlohmann::json::object()).state.directory);
  try {
    load_daemon_config(nlohmann::json::parse(R"({"sensor":{"gyro":{"noise_density_dps_rthz":"x"}}})"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.pointer, "/sensor/gyro/noise_density_dps_rthz");
  }
}

}  // namespace
}  // namespace rimu::config
