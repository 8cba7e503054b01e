#pragma once
// "host:port" as the config writes addresses (publish.control, publish.destinations):
// an IPv4 literal, a bracketed IPv6 literal ("[::1]:47830") or a host name.
#include <boost/asio/ip/udp.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rimu::publish {

struct HostPort {
  std::string host;  ///< without brackets
  std::uint16_t port = 0;
};

/// Splits "host:port" / "[v6]:port". nullopt (and `error` set to a short sentence) when the
/// text has no port, a bad port (1–65535), an empty host or an unbalanced bracket.
std::optional<HostPort> parse_host_port(std::string_view text, std::string& error);

/// The UDP endpoint of an address literal ("127.0.0.1:47830", "[::1]:47830"), or of the
/// first address a host name resolves to. Throws std::invalid_argument saying what is
/// wrong (the text is quoted in the message).
boost::asio::ip::udp::endpoint resolve_udp_endpoint(std::string_view text);

/// "127.0.0.1:47830", "[::1]:47830".
std::string to_string(const boost::asio::ip::udp::endpoint& ep);

}  // namespace rimu::publish
