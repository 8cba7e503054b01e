#pragma once
// "host:port" as the config writes addresses (publish.control, publish.destinations):
// an IPv4 literal, a bracketed IPv6 literal ("[::1]:47830") or a host name. The syntax
// only — what can be told without the world (name resolution is daemon/publish's).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/expected.hpp"

namespace rimu::net {

struct HostPort {
  std::string host;  ///< without brackets
  std::uint16_t port = 0;
};

/// Splits "host:port" / "[v6]:port". An Error (a short sentence, no pointer: the caller
/// names the key) when the text has no port, a bad port (1–65535), an empty host or an
/// unbalanced bracket.
Expected<HostPort> read_host_port(std::string_view text);

/// Nothing when `text` is an address rimud could use as far as can be told without
/// resolving names: the syntax of read_host_port, a bracketed host an IP literal, and a
/// host of digits and dots only (never a host name, RFC 1123 §2.1) a dotted-quad IPv4
/// literal. Otherwise the Error saying why not, the text quoted:
/// `"nowhere": expected HOST:PORT`.
Expected<void> check_host_port(std::string_view text);

}  // namespace rimu::net
