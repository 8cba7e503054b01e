#pragma once
// calibration.json: the learned installation constants in the state directory
// (INTERFACES.md "Further contract"). Read, validated and written here; the core knows no JSON.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/rm/installation.hpp"

namespace rimu::config {

inline constexpr const char* calibration_file_name = "calibration.json";

nlohmann::json calibration_to_json(const InstallationCalibration& c);
/// Throws ConfigError naming the JSON pointer of the first bad value.
InstallationCalibration calibration_from_json(const nlohmann::json& j);

/// The result of reading a state directory's file.
struct CalibrationLoad {
  std::optional<InstallationCalibration> calibration;  ///< usable constants
  bool present = false;  ///< a file was there
  std::string problem;   ///< why it was not used (empty: used, or absent)
};
/// Reads DIR/calibration.json for a platform with `magnets` magnets: absent, corrupt or
/// foreign (another magnet count, values out of range) files are reported and not used.
CalibrationLoad load_calibration(const std::string& directory, int magnets);
/// Writes DIR/calibration.json atomically (a temporary file renamed over it). Empty on
/// success, else what failed.
std::string save_calibration(const std::string& directory, const InstallationCalibration& c);

}  // namespace rimu::config
