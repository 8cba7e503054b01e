#pragma once
// Keeps a link up: opens it, notices its loss, and reopens it on a capped exponential
// backoff (at once when told the device re-appeared), optionally giving up after a
// bounded number of failed attempts.
#include "drivers/transport/backoff.hpp"
#include "drivers/transport/opener.hpp"
#include "drivers/transport/transport.hpp"

#include <boost/asio/io_context.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

namespace rimu::transport {

/// Options of the Reconnector (config section device.reconnect, with the backoff).
struct ReconnectOptions {
  BackoffOptions backoff{};
  /// Size of the read buffer the Reconnector reads into when it is given on_data.
  std::size_t read_buffer_bytes = 4096;
};

/// What the Reconnector tells its owner. Every callback runs on the io_context.
struct LinkCallbacks {
  /// The link is up. The transport stays valid until on_down or stop().
  std::function<void(Transport&)> on_up;
  /// The link went down, with a reason that says what to check.
  std::function<void(const std::string& reason)> on_down;
  /// A (re)open failed; the next attempt follows after `delay`. `attempt` counts the
  /// consecutive failures from 1.
  std::function<void(std::uint32_t attempt, std::chrono::milliseconds delay, const std::string& reason)> on_retry;
  /// max_retries consecutive attempts failed; the Reconnector stopped (rimud then exits EX_UNAVAILABLE).
  std::function<void(const std::string& reason)> on_give_up;
  /// When set, the Reconnector reads the link itself and hands over every chunk; a read
  /// error or end of stream takes the link down. When empty, the owner reads and calls
  /// link_failed() on errors.
  std::function<void(std::span<const std::byte> data)> on_data;
};

/// The state of the link.
enum class LinkState { idle, opening, up, waiting, gave_up, stopped };
const char* to_string(LinkState state);

/// Runs on one io_context thread; link_failed() and reconnect_now() may be called from
/// any thread (they post). Callbacks never run after stop() or destruction.
class Reconnector {
 public:
  Reconnector(boost::asio::io_context& io, std::unique_ptr<Opener> opener, ReconnectOptions options,
              LinkCallbacks callbacks);
  ~Reconnector();
  Reconnector(const Reconnector&) = delete;
  Reconnector& operator=(const Reconnector&) = delete;

  /// Opens for the first time (a failure goes on the backoff schedule like any other).
  void start();
  /// The owner's read or write failed: close the link, report on_down(reason), retry.
  void link_failed(std::string reason);
  /// The device (re)appeared (USB hotplug): if waiting for a retry, try now.
  void reconnect_now();
  /// Closes the link and stops retrying; no callback after this returns.
  void stop();

  LinkState state() const;
  /// The open link, or nullptr when it is not up.
  Transport* transport() const;
  /// The opener's description ("serial:/dev/ttyUSB0@115200").
  std::string description() const;
  /// The last failure or loss reason ("" when none yet).
  std::string last_reason() const;
  /// Consecutive failed attempts since the link was last up.
  std::uint32_t failures() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace rimu::transport
