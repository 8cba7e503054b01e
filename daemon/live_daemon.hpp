#pragma once
// rimud as a service: the threads around the pipeline.
//
//   I/O thread        io_context: DeviceLink (Reconnector reads, the config handshake, reed
//                     source edges posted to it, the status timer) → Pipeline (InputStage
//                     → CoreStage → OutputStage) → Publisher (control socket, leases,
//                     fan-out to subscribers and destinations; the MessageSink); overflow
//                     check                                              [realtime options]
//   recorder thread   its own queue of 4 KiB chunks → RotatingFile
//   main thread       io_context: signals (signalfd), sd_notify (READY, STATUS, WATCHDOG,
//                     RELOADING, STOPPING), reload, stop, the metrics listener
//                     (publish.metrics); libusb hotplug has its own thread
#include <memory>
#include <string>

#include "config/daemon_config.hpp"
#include "daemon/service/signal_fd.hpp"

namespace rimu {

class LiveDaemon {
 public:
  /// `signals` must have been created before any thread.
  LiveDaemon(const config::DaemonConfig& config, std::string config_path, service::SignalFd& signals);
  ~LiveDaemon();
  LiveDaemon(const LiveDaemon&) = delete;
  LiveDaemon& operator=(const LiveDaemon&) = delete;

  /// Runs until SIGTERM/SIGINT (0) or until bounded retries are exhausted (69); 78 for a
  /// publish section that cannot be used, 71 when the control socket (or the metrics
  /// listener) cannot be bound.
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rimu
