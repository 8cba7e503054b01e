#pragma once
// A TCP client link: a bridge on Wi-Fi, ser2net in front of a serial port, rimu-sim --tcp.
#include "drivers/transport/opener.hpp"
#include "drivers/transport/stream_transport.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace rimu::transport {

/// Options of the TCP transport (config section device.tcp).
struct TcpOptions {
  std::string host = "127.0.0.1";  ///< name or address, resolved on every connect
  std::uint16_t port = 4001;
  std::chrono::milliseconds connect_timeout{3000};
  bool no_delay = true;   ///< TCP_NODELAY (requests to the device are tiny)
  bool keepalive = true;  ///< SO_KEEPALIVE, so a vanished bridge is noticed eventually
};


/// "tcp:127.0.0.1:4001".
std::string describe(const TcpOptions& options);

using TcpTransport = StreamTransport<boost::asio::ip::tcp::socket>;

/// Resolves and connects (every address the name gives, in turn) within the timeout.
class TcpOpener : public Opener {
 public:
  TcpOpener(boost::asio::io_context& io, TcpOptions options);
  ~TcpOpener() override;
  void async_open(OpenHandler handler) override;
  void cancel() override;
  std::string description() const override { return describe(options_); }
  TransportKind kind() const override { return TransportKind::tcp; }

 private:
  struct Attempt;
  boost::asio::io_context& io_;
  TcpOptions options_;
  std::shared_ptr<Attempt> attempt_;
};

}  // namespace rimu::transport
