#include "daemon/live.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <optional>
#include <system_error>

#include "daemon/exit_status.hpp"
#include "daemon/live_daemon.hpp"
#include "daemon/log_setup.hpp"
#include "daemon/service/signal_fd.hpp"

namespace rimu {

int run_live(const config::DaemonConfig& config, const std::string& config_path) {
  // Before any thread: every thread inherits the blocked SIGTERM/SIGINT/SIGHUP, which then
  // only reach the signalfd.
  std::optional<service::SignalFd> signals;
  try {
    signals.emplace();
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "rimud: %s\n", e.what());
    return EX_OSERR;
  }
  std::signal(SIGPIPE, SIG_IGN);  // a vanished TCP peer is an error code, not a death
  setup_logging(config.log);
  LiveDaemon daemon(config, config_path, *signals);
  return daemon.run();
}

}  // namespace rimu
