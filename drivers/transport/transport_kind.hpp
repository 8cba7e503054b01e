#pragma once
// Which kind of link: device.transport in the config, and what a link failure's hint is
// chosen by (link_reason.hpp).
#include <optional>
#include <string_view>

namespace rimu::transport {

/// device.transport: serial | rfcomm | tcp.
enum class TransportKind { serial, rfcomm, tcp };

const char* to_string(TransportKind kind);
/// Parses "serial" | "rfcomm" | "tcp"; nullopt otherwise.
std::optional<TransportKind> parse_transport_kind(std::string_view text);

}  // namespace rimu::transport
