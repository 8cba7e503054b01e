#pragma once
// Where the real-time device's bytes go: a pseudo-terminal or a TCP listener, each with at
// most one reader at a time. Non-blocking, driven by the player's poll loop.
#include <poll.h>
#include <signal.h>

#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rimu::sim {

/// A change of the reader.
enum class LinkEvent : std::uint8_t { none, connected, disconnected };

/// A byte line to one reader at a time.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  Endpoint() = default;
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  /// Appends the descriptors to wait on (reading, and writing when `want_write`).
  virtual void add_waits(std::vector<pollfd>& fds, bool want_write) const = 0;
  /// Handles what the wait found on the descriptors add_waits() appended (same order);
  /// appends the bytes received to `in`.
  virtual LinkEvent service(std::span<const pollfd> fds, std::vector<std::uint8_t>& in) = 0;
  /// Writes without blocking: bytes written, 0 when the line is full, −1 when the reader is
  /// gone (call disconnect()).
  virtual std::ptrdiff_t write_some(std::span<const std::uint8_t> bytes) = 0;
  /// Forgets the current reader (after a write failure).
  virtual void disconnect() = 0;
  virtual bool connected() const = 0;
  /// The baud rate the reader set its end of the line to; nullopt when the line has none
  /// (TCP), so any rate the device talks at gets through.
  virtual std::optional<std::uint32_t> reader_baud() const { return std::nullopt; }
  /// The rate a new reader finds the line at (the device's): applied now when no reader is
  /// there and whenever a reader leaves, so a reader that sets no rate talks at the device's.
  virtual void set_idle_baud(std::uint32_t /*baud*/) {}
  /// For messages: "pty /tmp/mti -> /dev/pts/3", "tcp 127.0.0.1:40123".
  virtual std::string describe() const = 0;
};

/// One wait of a player's loop: ppoll on the endpoint's descriptors (writing too when
/// `want_write`) until `wait_until` (Pacer time), with the signals of `wait_mask` let
/// through, then service(): the bytes received are appended to `in`. `fds` is scratch. A
/// failed poll other than a signal is reported to `log` and returns none.
LinkEvent wait_and_service(Endpoint& endpoint, std::vector<pollfd>& fds, bool want_write, double wait_until,
                           const sigset_t& wait_mask, std::vector<std::uint8_t>& in, std::FILE* log);

}  // namespace rimu::sim
