#pragma once
// A serial tty (/dev/ttyUSB*, /dev/ttyACM*, /dev/ttyS*, /dev/rfcommN, a pseudo-terminal)
// as a Transport: raw 8N1 at any baud rate, exclusive, low latency.
#include "core/expected.hpp"
#include "drivers/transport/opener.hpp"
#include "drivers/transport/stream_transport.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include <memory>
#include <span>
#include <optional>
#include <string>

namespace rimu::transport {

/// Options of the serial transport (config section device.serial).
struct SerialOptions {
  /// The tty, reopened by this path after every loss (a udev symlink such as
  /// /dev/rimu-mti0 or /dev/serial/by-id/... follows a re-enumerated device).
  std::string path = "/dev/ttyUSB0";
  /// Line rate: a rate the MTi-1 supports (xbus::baud_code_of_rate, the one baud rule);
  /// rates without a termios B-constant are set with BOTHER if the driver takes them.
  unsigned baud = 115200;
  /// TIOCEXCL: a second open of the port fails with EBUSY (except for CAP_SYS_ADMIN).
  bool exclusive = true;
  /// ASYNC_LOW_LATENCY where the driver supports it (ignored on pseudo-terminals).
  bool low_latency = true;
  /// RTS/CTS hardware flow control (the MTi-1 holds its output while CTS is high).
  bool rtscts = false;
};

/// Nothing when usable, else the Error naming the member at fault ("/baud": "12345 is not a
/// rate the MTi-1 supports (4800, …)").
Expected<void> validate(const SerialOptions& options);

/// "serial:/dev/ttyUSB0@115200".
std::string describe(const SerialOptions& options);

/// An open tty.
class SerialTransport : public StreamTransport<boost::asio::posix::stream_descriptor> {
 public:
  using StreamTransport::StreamTransport;
  /// The tty's file descriptor (e.g. for TIOCMGET); -1 when closed.
  int native_handle() { return stream().is_open() ? stream().native_handle() : -1; }
};

/// Opens and configures the tty synchronously: O_NONBLOCK|O_NOCTTY|O_CLOEXEC, TIOCEXCL,
/// raw 8N1 (no echo, no line discipline processing, no software flow control), CLOCAL,
/// the baud rate (B-constants where one exists, else termios2/BOTHER via TCSETS2,
/// verified by reading it back), low latency, then flushes stale input.
/// On failure the Error (OpenResult's kinds; its message says what to check).
Expected<std::unique_ptr<SerialTransport>> open_serial(boost::asio::io_context& io, const SerialOptions& options);

/// Opener for the serial transport (opens by path each time).
class SerialOpener : public Opener {
 public:
  SerialOpener(boost::asio::io_context& io, SerialOptions options);
  void async_open(OpenHandler handler) override;
  void cancel() override {}
  std::string description() const override { return describe(options_); }
  TransportKind kind() const override { return TransportKind::serial; }
  /// The rate the next opens use (after the device was switched with SetBaudrate).
  void set_baud(unsigned baud) { options_.baud = baud; }
  unsigned baud() const { return options_.baud; }

 private:
  boost::asio::io_context& io_;
  SerialOptions options_;
};

}  // namespace rimu::transport
