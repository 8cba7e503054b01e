#include "daemon/calibration_store.hpp"

#include <cstdlib>

#include "config/calibration_file.hpp"

namespace rimu {

std::string resolve_state_directory(const config::StateOptions& o) {
  if (o.directory) return *o.directory;
  const char* env = std::getenv("STATE_DIRECTORY");
  if (!env) return {};
  const std::string s = env;
  return s.substr(0, s.find(':'));
}

std::optional<InstallationCalibration> CalibrationStore::load(int magnets, std::string& report) const {
  report.clear();
  if (!enabled()) return std::nullopt;
  const config::CalibrationLoad l = config::load_calibration(dir_, magnets);
  if (!l.problem.empty()) {
    report = l.problem;
    return std::nullopt;
  }
  if (l.calibration) {
    const InstallationCalibration& c = *l.calibration;
    report = dir_ + "/" + config::calibration_file_name + ": installation constants applied (magnets from " +
             std::to_string(c.magnet_revs) + " revolutions, axial scale from " + std::to_string(c.axial_scale_revs) +
             ", gyro coupling from " + std::to_string(c.coupling_revs) + ", rate profile from " +
             std::to_string(c.profile_revs) + ")";
  }
  return l.calibration;
}

std::string CalibrationStore::save(const InstallationCalibration& c) const {
  if (!enabled() || !c.any()) return {};
  return config::save_calibration(dir_, c);
}

void CalibrationSaver::on_installation(const InstallationCalibration& c) {
  std::string err = store_.save(c);
  if (err.empty() || err == last_error_) return;
  if (report_) report_(err);
  last_error_ = std::move(err);
}

}  // namespace rimu
