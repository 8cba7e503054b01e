#pragma once
// rimud as a service: transports, device session, threads, publisher, recorder, sd_notify.
#include <string>

#include "config/daemon_config.hpp"

namespace rimu {

/// Runs until SIGTERM/SIGINT; returns the process exit code (0, or 69 when the device stays
/// unavailable after bounded retries). `config_path` is re-read on SIGHUP.
int run_live(const config::DaemonConfig& config, const std::string& config_path);

}  // namespace rimu
