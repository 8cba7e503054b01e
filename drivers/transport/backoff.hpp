#pragma once
// Capped exponential backoff between reconnect attempts (no jitter: one daemon per device).
#include "core/expected.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace rimu::transport {

/// Options of the reconnect schedule (config section device.reconnect).
struct BackoffOptions {
  std::chrono::milliseconds initial{250};  ///< delay before the first retry
  std::chrono::milliseconds max{10000};    ///< the delay never grows past this
  double factor = 2.0;                     ///< growth per failed attempt (>= 1)
  /// Consecutive failed attempts tolerated before giving up (the daemon then exits 69);
  /// nullopt retries forever.
  std::optional<std::uint32_t> max_retries;
};

/// Nothing when usable, else the Error naming the member at fault ("/path") and what is wrong.
Expected<void> validate(const BackoffOptions& options);

/// The delay before retry number `attempt` (0 = the first retry after a failure or loss):
/// min(max, initial · factor^attempt). Pure.
std::chrono::milliseconds backoff_delay(const BackoffOptions& options, std::uint32_t attempt);

}  // namespace rimu::transport
