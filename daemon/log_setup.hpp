#pragma once
// rimud's logging: spdlog to stderr, the level from `log.level`, and with `log.journald`
// each line prefixed with its sd-daemon priority (<3> error … <7> debug) so that journald
// files it under the right priority, without a timestamp (journald adds one).
#include <string>

#include "config/daemon_config.hpp"

namespace rimu {

/// Configures the default logger. Call before any thread starts.
void setup_logging(const config::LogOptions& options);

/// Changes the level while running (SIGHUP); thread-safe.
void set_log_level(const std::string& level);

}  // namespace rimu
