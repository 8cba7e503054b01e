#pragma once
// The systemd watchdog: its interval ($WATCHDOG_USEC for $WATCHDOG_PID) and a gate that
// lets WATCHDOG=1 through only while data flows, so that a daemon alive but starved of
// data gets restarted.
#include <chrono>
#include <optional>
#include <string_view>

#include <sys/types.h>

namespace rimu::service {

/// The watchdog interval from the two environment values: nullopt when WATCHDOG_USEC is
/// unset, not a positive integer, or WATCHDOG_PID is set and is not `self`. Pure.
std::optional<std::chrono::microseconds> watchdog_interval(std::optional<std::string_view> watchdog_usec,
                                                           std::optional<std::string_view> watchdog_pid, pid_t self);

/// The same from this process's environment.
std::optional<std::chrono::microseconds> watchdog_interval_from_environment();

/// Decides when to send WATCHDOG=1: at most every interval/2, and only when data arrived
/// since the previous ping. Pure (the caller passes the time).
class WatchdogGate {
 public:
  using Clock = std::chrono::steady_clock;
  explicit WatchdogGate(std::chrono::microseconds interval);

  /// Data (a sample) arrived at `now`.
  void data_seen(Clock::time_point now) { last_data_ = now; have_data_ = true; }
  /// True when a ping is due now; the caller then sends WATCHDOG=1. Call it from a timer
  /// (every interval/4, say).
  bool should_ping(Clock::time_point now);
  /// How often the caller's timer should ask.
  std::chrono::microseconds poll_period() const { return interval_ / 4; }

 private:
  std::chrono::microseconds interval_;
  Clock::time_point last_data_{};
  Clock::time_point last_ping_{};
  bool have_data_ = false;
  bool pinged_ = false;
};

}  // namespace rimu::service
