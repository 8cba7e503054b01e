#pragma once
// The systemd notification protocol (sd_notify(3)), spoken directly: one datagram of
// newline-separated KEY=VALUE assignments to the AF_UNIX socket named in $NOTIFY_SOCKET
// ('@' first: Linux abstract namespace). No libsystemd.
#include <cstdint>
#include <string>
#include <string_view>

namespace rimu::service {

/// Sends notifications to the service manager. Without $NOTIFY_SOCKET (not started by
/// systemd with Type=notify) every call is a no-op that returns true.
class SdNotifier {
 public:
  /// From $NOTIFY_SOCKET (disabled when unset or empty).
  static SdNotifier from_environment();
  /// To an explicit socket address ("/run/systemd/notify", "@abstract"); empty = disabled.
  explicit SdNotifier(std::string socket_address);
  ~SdNotifier();
  SdNotifier(SdNotifier&& other) noexcept;
  SdNotifier& operator=(SdNotifier&& other) noexcept;
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;

  bool enabled() const { return !address_.empty(); }
  const std::string& address() const { return address_; }

  /// Sends `state` as one datagram. False on failure (the error is logged once and kept
  /// in last_error()).
  bool notify(std::string_view state);

  /// READY=1 (start-up finished, or a reload finished), with an optional STATUS=.
  bool ready(std::string_view status = {});
  /// STATUS=<text> (one line; newlines are replaced by spaces).
  bool status(std::string_view text);
  /// WATCHDOG=1. The caller decides when: only while data flows.
  bool watchdog();
  /// STOPPING=1.
  bool stopping();
  /// RELOADING=1 with MONOTONIC_USEC=<CLOCK_MONOTONIC now>, as Type=notify-reload wants.
  bool reloading();
  /// RELOADING=1 with an explicit MONOTONIC_USEC.
  bool reloading(std::uint64_t monotonic_usec);

  const std::string& last_error() const { return last_error_; }

 private:
  std::string address_;
  int fd_ = -1;
  std::string last_error_;
  bool error_logged_ = false;
};

/// CLOCK_MONOTONIC in microseconds.
std::uint64_t monotonic_usec();

}  // namespace rimu::service
