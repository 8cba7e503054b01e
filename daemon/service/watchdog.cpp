#include "daemon/service/watchdog.hpp"

#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <cstdlib>

namespace rimu::service {
namespace {

std::optional<std::uint64_t> parse_unsigned(std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<std::string_view> env(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) return std::nullopt;
  return std::string_view(v);
}

}  // namespace

std::optional<std::chrono::microseconds> watchdog_interval(std::optional<std::string_view> watchdog_usec,
                                                           std::optional<std::string_view> watchdog_pid, pid_t self) {
  if (!watchdog_usec) return std::nullopt;
  const auto usec = parse_unsigned(*watchdog_usec);
  if (!usec || *usec == 0) return std::nullopt;
  if (watchdog_pid && !watchdog_pid->empty()) {
    const auto pid = parse_unsigned(*watchdog_pid);
    if (!pid || static_cast<pid_t>(*pid) != self) return std::nullopt;  // meant for another process
  }
  return std::chrono::microseconds(static_cast<std::chrono::microseconds::rep>(*usec));
}

std::optional<std::chrono::microseconds> watchdog_interval_from_environment() {
  return watchdog_interval(env("WATCHDOG_USEC"), env("WATCHDOG_PID"), ::getpid());
}

WatchdogGate::WatchdogGate(std::chrono::microseconds interval) : interval_(interval) {}

bool WatchdogGate::should_ping(Clock::time_point now) {
  if (!have_data_) return false;
  if (pinged_ && last_data_ <= last_ping_) return false;  // nothing new since the last ping
  if (pinged_ && now - last_ping_ < interval_ / 2) return false;
  last_ping_ = now;
  pinged_ = true;
  return true;
}

}  // namespace rimu::service
