#pragma once
// The byte link to the device, whatever carries it (serial tty, Bluetooth RFCOMM, TCP).
#include <boost/system/error_code.hpp>

#include <cstddef>
#include <functional>
#include <span>
#include <string>

namespace rimu::transport {

/// Completion of a read or write: the error (none on success) and the bytes transferred.
/// A handler capturing at most two pointers is stored without allocating.
using IoHandler = std::function<void(const boost::system::error_code&, std::size_t)>;

/// An open byte link driven by an Asio io_context. Not thread-safe: use it from the
/// thread running its io_context. Handlers always run on that io_context, never inline.
class Transport {
 public:
  virtual ~Transport() = default;
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// Reads what is available (at least one byte) into `buffer`, which the caller owns
  /// and keeps alive until the handler runs. End of stream arrives as asio::error::eof.
  virtual void async_read_some(std::span<std::byte> buffer, IoHandler handler) = 0;
  /// Writes all of `data` (kept alive by the caller until the handler runs).
  virtual void async_write(std::span<const std::byte> data, IoHandler handler) = 0;
  /// Closes the link; pending operations complete with asio::error::operation_aborted.
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  /// What this link is, for logs and `status`: "serial:/dev/ttyUSB0@115200",
  /// "tcp:127.0.0.1:4001", "rfcomm:00:11:22:33:44:55@1".
  virtual const std::string& description() const = 0;
};

}  // namespace rimu::transport
