#pragma once
// Bluetooth SPP as an RFCOMM stream socket (AF_BLUETOOTH/BTPROTO_RFCOMM through Asio's
// generic stream protocol). A bound /dev/rfcommN TTY works through the serial transport.
#include "core/expected.hpp"
#include "drivers/transport/bluetooth_address.hpp"
#include "drivers/transport/opener.hpp"
#include "drivers/transport/stream_transport.hpp"

#include <boost/asio/generic/stream_protocol.hpp>
#include <boost/asio/io_context.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace rimu::transport {

/// Options of the RFCOMM transport (config section device.rfcomm).
struct RfcommOptions {
  std::string address = "00:11:22:33:44:55";  ///< the bridge's BD_ADDR
  std::uint8_t channel = 1;                   ///< RFCOMM server channel 1–30 (SPP is usually 1)
  std::chrono::milliseconds connect_timeout{10000};  ///< paging a device can take seconds
};

/// The address's form (parse_bdaddr), else the Error naming /address. The ranges of channel and
/// connect_timeout are the config schema's (config/daemon_config.cpp).
Expected<void> validate(const RfcommOptions& options);

/// "rfcomm:00:11:22:33:44:55@1".
std::string describe(const RfcommOptions& options);

/// Asio's generic endpoint for an RFCOMM address.
boost::asio::generic::stream_protocol::endpoint rfcomm_endpoint(const BdAddr& address, std::uint8_t channel);

using RfcommTransport = StreamTransport<boost::asio::generic::stream_protocol::socket>;

/// Connects an RFCOMM socket within the timeout. Without Bluetooth (no adapter, no
/// kernel support, or the address family filtered) it fails with a reason saying so.
class RfcommOpener : public Opener {
 public:
  /// `options` should pass validate(): with a malformed address every open fails with
  /// that Error (kind invalid, pointer "/address").
  RfcommOpener(boost::asio::io_context& io, RfcommOptions options);
  ~RfcommOpener() override;
  void async_open(OpenHandler handler) override;
  void cancel() override;
  std::string description() const override { return describe(options_); }
  TransportKind kind() const override { return TransportKind::rfcomm; }

 private:
  struct Attempt;
  boost::asio::io_context& io_;
  RfcommOptions options_;
  Expected<BdAddr> address_;  ///< options_.address parsed once
  std::shared_ptr<Attempt> attempt_;
};

}  // namespace rimu::transport
