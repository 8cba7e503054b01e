#pragma once
// The state directory's calibration.json as the daemon uses it: read once at start,
// written whenever the core has learned a constant (INTERFACES.md "Further contract").
#include <functional>
#include <optional>
#include <string>

#include "config/daemon_config.hpp"
#include "core/rm/installation.hpp"
#include "daemon/pipeline/installation_sink.hpp"

namespace rimu {

/// `state.directory`, or when the key is absent the first entry of STATE_DIRECTORY
/// (systemd's StateDirectory=), else "" (no state kept).
std::string resolve_state_directory(const config::StateOptions& o);

class CalibrationStore {
 public:
  explicit CalibrationStore(std::string directory) : dir_(std::move(directory)) {}
  bool enabled() const { return !dir_.empty(); }
  const std::string& directory() const { return dir_; }

  /// The saved constants for `magnets` magnets, if a usable file is there. `report` says
  /// what happened for a person ("" when there was no file).
  std::optional<InstallationCalibration> load(int magnets, std::string& report) const;
  /// Saves when anything is learned; returns what failed ("" on success or nothing to save).
  std::string save(const InstallationCalibration& c) const;

 private:
  std::string dir_;
};

/// Saves what the pipeline learned into the store (live and replay alike: a few times a
/// run, a small file renamed into place); each new failure is reported once.
class CalibrationSaver final : public pipeline::InstallationSink {
 public:
  /// `report(error)`: says a failure where the daemon logs (live: the journal, replay: stderr).
  CalibrationSaver(const CalibrationStore& store, std::function<void(const std::string&)> report)
      : store_(store), report_(std::move(report)) {}
  void on_installation(const InstallationCalibration& c) override;

 private:
  const CalibrationStore& store_;
  std::function<void(const std::string&)> report_;
  std::string last_error_;
};

}  // namespace rimu
