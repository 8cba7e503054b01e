#pragma once
// SIGTERM, SIGINT and SIGHUP as a readable file descriptor (signalfd), for the daemon's
// Asio loop: wrap fd() in an asio::posix::stream_descriptor, async_wait(wait_read), then
// read() and act on the returned signal.
#include <signal.h>

#include <optional>
#include <vector>

namespace rimu::service {

/// What a service signal asks for.
enum class ServiceSignal { stop, reload };

/// SIGTERM/SIGINT → stop, SIGHUP → reload; nullopt for others.
std::optional<ServiceSignal> classify(int signo);

/// Blocks the signals in the calling thread and opens a signalfd for them. Construct it
/// in main() before starting any thread, so every thread inherits the blocked mask and
/// the signals reach only this fd. Restores the previous mask on destruction.
class SignalFd {
 public:
  /// SIGTERM, SIGINT, SIGHUP by default. Throws std::system_error on failure.
  explicit SignalFd(std::vector<int> signals = default_signals());
  ~SignalFd();
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;

  /// Non-blocking, close-on-exec.
  int fd() const { return fd_; }
  /// The next pending signal number, or nullopt when none is pending.
  std::optional<int> read();

  static std::vector<int> default_signals();

 private:
  int fd_ = -1;
  std::vector<int> signals_;
  bool restore_ = false;
  sigset_t old_mask_{};
};

}  // namespace rimu::service
