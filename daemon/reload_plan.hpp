#pragma once
// SIGHUP: what a re-read config changes. Settings that can change while running
// (publish allow-list, destinations and their streams, status period, max subscribers,
// error rate; log level) are applied; every other difference needs a restart and is
// reported, never half-applied. The plan is computed completely before anything is
// applied, so a bad value applies nothing.
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "core/expected.hpp"
#include "daemon/publish/publish_settings.hpp"

namespace rimu {

struct ReloadPlan {
  /// The config the daemon runs with afterwards: the running one with the live settings
  /// taken from the new file (the base of the next reload's comparison).
  config::DaemonConfig next_running;
  /// JSON pointers of changed settings applied now ("/publish/destinations", …).
  std::vector<std::string> applied;
  /// JSON pointers of changed settings that need a restart ("/rm/mode", …).
  std::vector<std::string> restart_needed;
  publish::PublishSettings publish;  ///< validated, for the publisher
  bool log_level_changed = false;
};

/// The Error of PublishSettings::from_options (text() "<pointer>: <what>") when a live
/// setting is unusable.
Expected<ReloadPlan> plan_reload(const config::DaemonConfig& running, const config::DaemonConfig& next);

/// "a, b, c" (or "none").
std::string join_pointers(const std::vector<std::string>& pointers);

}  // namespace rimu
