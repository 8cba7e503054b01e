#pragma once
// The device section's choice of link and the factory that turns it into an Opener.
#include "core/expected.hpp"
#include "drivers/transport/opener.hpp"
#include "drivers/transport/rfcomm_transport.hpp"
#include "drivers/transport/serial_transport.hpp"
#include "drivers/transport/tcp_transport.hpp"

#include <boost/asio/io_context.hpp>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace rimu::transport {

/// Config section `device` (the transport part): the kind and each kind's options.
struct TransportOptions {
  TransportKind kind = TransportKind::serial;
  SerialOptions serial{};
  RfcommOptions rfcomm{};
  TcpOptions tcp{};
};

/// Checks the options of the chosen kind; nothing when usable, else the Error naming the
/// member below the kind ("/serial/baud") and what is wrong.
Expected<void> validate(const TransportOptions& options);

/// The Opener for the chosen kind (`options` should pass validate(): see each Opener).
std::unique_ptr<Opener> make_opener(boost::asio::io_context& io, const TransportOptions& options);

}  // namespace rimu::transport
