#include "drivers/transport/transport_options.hpp"

namespace rimu::transport {

const char* to_string(TransportKind kind) {
  switch (kind) {
    case TransportKind::serial: return "serial";
    case TransportKind::rfcomm: return "rfcomm";
    case TransportKind::tcp: return "tcp";
  }
  return "?";
}

std::optional<TransportKind> parse_transport_kind(std::string_view text) {
  if (text == "serial") return TransportKind::serial;
  if (text == "rfcomm") return TransportKind::rfcomm;
  if (text == "tcp") return TransportKind::tcp;
  return std::nullopt;
}

Expected<void> validate(const TransportOptions& o) {
  Expected<void> ok;
  switch (o.kind) {
    case TransportKind::serial: ok = validate(o.serial); break;
    case TransportKind::rfcomm: ok = validate(o.rfcomm); break;
    case TransportKind::tcp: break;  // host, port, connect_timeout: ranges of one field, the schema's
  }
  if (!ok) return ok.error().within(to_string(o.kind));
  return {};
}

std::unique_ptr<Opener> make_opener(boost::asio::io_context& io, const TransportOptions& o) {
  switch (o.kind) {
    case TransportKind::serial: return std::make_unique<SerialOpener>(io, o.serial);
    case TransportKind::rfcomm: return std::make_unique<RfcommOpener>(io, o.rfcomm);
    case TransportKind::tcp: return std::make_unique<TcpOpener>(io, o.tcp);
  }
  return nullptr;
}

}  // namespace rimu::transport
