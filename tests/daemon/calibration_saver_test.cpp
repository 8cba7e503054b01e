// CalibrationSaver, the one saver of learned constants (live and replay): each new failure
// is reported once, nothing is reported while saving works or there is nothing to save.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "daemon/calibration_store.hpp"

namespace rimu {
namespace {

InstallationCalibration learned() {
  InstallationCalibration c;
  c.axial_scale_revs = 8;
  c.axial_scale = 0.001;
  return c;
}

TEST(CalibrationSaver, AFailureIsReportedOnceUntilItChanges) {
  const CalibrationStore store("/proc/rimu-cannot-be-here");
  std::vector<std::string> reports;
  CalibrationSaver saver(store, [&](const std::string& e) { reports.push_back(e); });
  saver.on_installation(InstallationCalibration{});  // nothing learned: nothing to save
  EXPECT_TRUE(reports.empty());
  saver.on_installation(learned());
  saver.on_installation(learned());
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_NE(reports[0].find("/proc/rimu-cannot-be-here"), std::string::npos) << reports[0];
}

TEST(CalibrationSaver, SavesIntoTheStateDirectory) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("rimu-calibration-saver-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CalibrationStore store(dir.string());
  std::vector<std::string> reports;
  CalibrationSaver saver(store, [&](const std::string& e) { reports.push_back(e); });
  saver.on_installation(learned());
  EXPECT_TRUE(reports.empty()) << reports.front();
  std::string report;
  const std::optional<InstallationCalibration> back = store.load(4, report);
  ASSERT_TRUE(back) << report;
  EXPECT_EQ(back->axial_scale_revs, 8);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rimu
