#include "config/calibration_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "config/json_reader.hpp"
#include "core/units.hpp"

namespace rimu::config {
namespace {
constexpr const char* format_name = "rimu-calibration";
}  // namespace

nlohmann::json calibration_to_json(const InstallationCalibration& c) {
  nlohmann::json j;
  j["format"] = format_name;
  j["version"] = 1;
  j["magnets"] = c.magnets;
  nlohmann::json a = nlohmann::json::array();
  for (int k = 0; k < c.magnets && k < InstallationCalibration::max_magnets; ++k)
    a.push_back(c.magnet_angles[static_cast<std::size_t>(k)] * rad_to_deg);
  j["magnet_angles_deg"] = a;
  j["magnet_revs"] = c.magnet_revs;
  j["axial_scale"] = c.axial_scale;
  j["axial_scale_revs"] = c.axial_scale_revs;
  j["gyr_coupling"] = {c.gyr_coupling.x(), c.gyr_coupling.y()};
  j["coupling_revs"] = c.coupling_revs;
  j["rate_profile"] = c.rate_profile;
  j["profile_revs"] = c.profile_revs;
  j["axial_acc_mps2"] = c.axial_acc;
  j["axial_acc_s"] = c.axial_acc_s;
  j["in_plane_scale"] = c.in_plane_scale;
  j["in_plane_scale_s"] = c.in_plane_scale_s;
  const double dps_per_g = rad_to_deg * standard_gravity;
  j["gyro_g_sensitivity_dps_per_g"] = {c.g_sensitivity.x() * dps_per_g, c.g_sensitivity.y() * dps_per_g};
  j["gyro_g_sensitivity_s"] = {c.g_sensitivity_s.x(), c.g_sensitivity_s.y()};
  return j;
}

InstallationCalibration calibration_from_json(const nlohmann::json& doc) {
  InstallationCalibration c;
  ObjectReader r(doc, "");
  std::string format;
  r.read("format", format);
  if (format != format_name) throw ConfigError("/format", "expected \"rimu-calibration\": not a rimu calibration file");
  int version = 0;
  r.read_integer("version", version, 1, 1000);
  if (version != 1) throw ConfigError("/version", "version " + std::to_string(version) + " is not known (1 is)");
  r.read_integer("magnets", c.magnets, 2, InstallationCalibration::max_magnets);
  std::vector<double> angles;
  r.read_numbers("magnet_angles_deg", angles, static_cast<std::size_t>(c.magnets), static_cast<std::size_t>(c.magnets),
                 NumberRange::closed(-360, 720));
  for (std::size_t k = 0; k < angles.size(); ++k) c.magnet_angles[k] = angles[k] / rad_to_deg;
  r.read_integer("magnet_revs", c.magnet_revs, 0, 1 << 30);
  r.read_number("axial_scale", c.axial_scale, NumberRange::closed(-0.05, 0.05));
  r.read_integer("axial_scale_revs", c.axial_scale_revs, 0, 1 << 30);
  std::vector<double> g;
  r.read_numbers("gyr_coupling", g, 2, 2, NumberRange::closed(-0.1, 0.1));
  if (g.size() == 2) c.gyr_coupling = Eigen::Vector2d(g[0], g[1]);
  r.read_integer("coupling_revs", c.coupling_revs, 0, 1 << 30);
  // Absent in files written before the profile was kept: not learned. Files written before
  // session 17 hold harmonics 1..3 (6 terms); the higher ones are then 0.
  std::vector<double> profile;
  r.read_numbers("rate_profile", profile, InstallationCalibration::old_profile_terms,
                 InstallationCalibration::profile_terms, NumberRange::closed(-0.5, 0.5));
  if (!profile.empty() && profile.size() != InstallationCalibration::old_profile_terms &&
      profile.size() != InstallationCalibration::profile_terms)
    throw ConfigError("/rate_profile", "expected " + std::to_string(InstallationCalibration::profile_terms) +
                                           " terms [a1, b1, …, a8, b8] (or 6, harmonics 1..3), got " +
                                           std::to_string(profile.size()));
  std::copy(profile.begin(), profile.end(), c.rate_profile.begin());
  r.read_integer("profile_revs", c.profile_revs, 0, 1 << 30);
  // Absent in files written before the axial accelerometer was estimated: not learned.
  r.read_number("axial_acc_mps2", c.axial_acc, NumberRange::closed(-0.5, 0.5));
  r.read_number("axial_acc_s", c.axial_acc_s, NumberRange::closed(0, 1e9));
  // Absent in files written before the in-plane scale was estimated (session 18): not learned.
  r.read_number("in_plane_scale", c.in_plane_scale, NumberRange::closed(-0.01, 0.01));
  r.read_number("in_plane_scale_s", c.in_plane_scale_s, NumberRange::closed(0, 1e9));
  // Absent in files written before the g-sensitivity was estimated: not learned.
  std::vector<double> gs, gs_s;
  r.read_numbers("gyro_g_sensitivity_dps_per_g", gs, 2, 2, NumberRange::closed(-0.05, 0.05));
  if (gs.size() == 2) c.g_sensitivity = Eigen::Vector2d(gs[0], gs[1]) / (rad_to_deg * standard_gravity);
  r.read_numbers("gyro_g_sensitivity_s", gs_s, 2, 2, NumberRange::closed(0, 1e9));
  if (gs_s.size() == 2) c.g_sensitivity_s = Eigen::Vector2d(gs_s[0], gs_s[1]);
  r.finish();
  return c;
}

CalibrationLoad load_calibration(const std::string& directory, int magnets) {
  CalibrationLoad out;
  const std::string path = directory + "/" + calibration_file_name;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    if (errno != ENOENT) {
      out.present = true;
      out.problem = path + ": " + std::strerror(errno);
    }
    return out;
  }
  std::fclose(f);
  out.present = true;
  try {
    const std::optional<std::string> text = read_text_file(path);
    if (!text) throw ConfigError("", "cannot read", ErrorKind::unreadable);
    InstallationCalibration c = calibration_from_json(parse_json_with_comments(*text, path));
    if (auto ok = c.validate(magnets); !ok) {
      out.problem = path + ": " + ok.error().text() + " (ignored)";
      return out;
    }
    out.calibration = c;
  } catch (const ConfigError& e) {
    out.problem = path + ": " + e.what() + " (ignored)";
  } catch (const std::exception& e) {
    out.problem = path + ": " + e.what() + " (ignored)";
  }
  return out;
}

std::string save_calibration(const std::string& directory, const InstallationCalibration& c) {
  const std::string path = directory + "/" + calibration_file_name;
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return "cannot write " + tmp + ": " + std::strerror(errno);
  const std::string text = calibration_to_json(c).dump(2) + "\n";
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    return "cannot write " + tmp + ": " + std::strerror(errno);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    return "cannot rename " + tmp + " to " + path + ": " + err;
  }
  return {};
}

}  // namespace rimu::config
