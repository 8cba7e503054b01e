#pragma once
// Reed edges from a serial port's modem status line: a thread blocks in TIOCMIWAIT,
// stamps each wake-up with CLOCK_MONOTONIC and reads the level with TIOCMGET.
#include "drivers/reed/gpio_reed_source.hpp"  // ReedCallbacks
#include "drivers/reed/modem_edge_detector.hpp"
#include "drivers/reed/modem_port.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

namespace rimu::reed {

/// CLOCK_MONOTONIC in nanoseconds (the default timestamp source).
std::int64_t monotonic_ns();

/// The signal that interrupts the watcher's TIOCMIWAIT on stop (SIGRTMIN + 4). A no-op
/// handler without SA_RESTART is installed for it, and the watcher thread unblocks it.
int modem_wake_signal();

/// Watches one modem status line on its own thread.
class ModemReedSource {
 public:
  /// Opens the port (throws std::system_error with a clear message) and starts.
  ModemReedSource(const ModemOptions& options, ReedCallbacks callbacks);
  /// With any port (a scripted one in tests) and timestamp source.
  ModemReedSource(std::unique_ptr<ModemPort> port, ModemLine line, bool invert, ReedCallbacks callbacks,
                  std::function<std::int64_t()> clock = monotonic_ns);
  ~ModemReedSource();
  ModemReedSource(const ModemReedSource&) = delete;
  ModemReedSource& operator=(const ModemReedSource&) = delete;

  /// Interrupts the wait (signalling the thread until it leaves) and joins; idempotent.
  void stop();
  /// True while the thread runs (false after an error or stop()).
  bool running() const { return running_.load(); }

 private:
  void run();

  std::unique_ptr<ModemPort> port_;
  ModemLine line_;
  bool invert_;
  ReedCallbacks callbacks_;
  std::function<std::int64_t()> clock_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace rimu::reed
