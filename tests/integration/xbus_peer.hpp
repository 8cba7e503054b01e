#pragma once
// The host's end of an Xbus line in integration tests: sends requests to rimu-sim over a
// pseudo-terminal or TCP and collects the frames it answers with, each wait bounded.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/xbus/frame_parser.hpp"

namespace rimu::test {

/// One frame as received.
struct ReceivedFrame {
  std::uint8_t mid = 0;
  std::vector<std::uint8_t> payload;
};

/// How many of `frames` have `mid`.
std::size_t count_of(const std::vector<ReceivedFrame>& frames, std::uint8_t mid);

class XbusPeer {
 public:
  /// Opens a pty (by a path or symlink) in raw mode; nullptr when it cannot.
  static std::unique_ptr<XbusPeer> open_pty(const std::string& path);
  /// Connects to 127.0.0.1:port; nullptr when it cannot.
  static std::unique_ptr<XbusPeer> connect_tcp(std::uint16_t port);
  ~XbusPeer();
  XbusPeer(const XbusPeer&) = delete;
  XbusPeer& operator=(const XbusPeer&) = delete;

  int fd() const { return fd_; }
  /// Writes a complete frame (or any bytes).
  void send(const std::vector<std::uint8_t>& bytes) const;
  /// Frames received within `duration`.
  std::vector<ReceivedFrame> read_for(std::chrono::milliseconds duration);
  /// Reads until a frame with `mid` (or, when `or_error`, an Error) arrives within
  /// `timeout`; the frames before it go to `before` when given.
  std::optional<ReceivedFrame> read_until(std::uint8_t mid, std::chrono::milliseconds timeout,
                                          std::vector<ReceivedFrame>* before = nullptr, bool or_error = true);
  /// Reads until `count` frames with `mid` arrived (the frames read, the last one with
  /// `mid` last), or `timeout` passed (then fewer: check with count_of()).
  std::vector<ReceivedFrame> read_until_count(std::uint8_t mid, std::size_t count, std::chrono::milliseconds timeout);
  /// Reads until `done(frames so far)` says so or `timeout` passed; the frames read.
  std::vector<ReceivedFrame> read_until_done(const std::function<bool(const std::vector<ReceivedFrame>&)>& done,
                                             std::chrono::milliseconds timeout);
  /// Sends a request and waits for its reply (or an Error): at most `timeout` (a bound for
  /// a loaded machine, not an expectation of speed).
  std::optional<ReceivedFrame> request(const std::vector<std::uint8_t>& frame, std::uint8_t reply_mid,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(15));
  /// Sets this end of a pty to `baud` (as a host switches its UART after SetBaudrate).
  bool set_baud(std::uint32_t baud) const;
  /// Bytes received by the line and not read yet (TIOCINQ).
  std::size_t pending_bytes() const;
  /// Whether the peer closed (end of stream seen).
  bool closed() const { return closed_; }

 private:
  explicit XbusPeer(int fd) : fd_(fd) {}
  /// Reads what arrives until `deadline` or until `stop` says so; false on timeout.
  void pump(std::chrono::steady_clock::time_point deadline, std::vector<ReceivedFrame>& out,
            const std::function<bool(const ReceivedFrame&)>& stop);

  int fd_;
  xbus::FrameParser parser_;
  std::vector<ReceivedFrame> queued_;  ///< parsed but not yet handed out
  bool closed_ = false;
};

}  // namespace rimu::test
