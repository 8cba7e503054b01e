#pragma once
// "host:port" as the config writes addresses (publish.control, publish.destinations):
// an IPv4 literal, a bracketed IPv6 literal ("[::1]:47830") or a host name.
#include <boost/asio/ip/udp.hpp>

#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "drivers/net/host_port.hpp"

// The syntax alone is drivers/net's (net::read_host_port, net::check_host_port: what the
// config checks without the world); this adds name resolution.

namespace rimu::publish {

/// The UDP endpoint of an address literal ("127.0.0.1:47830", "[::1]:47830"), or of the
/// first address a host name resolves to. Else an Error without a pointer saying what is
/// wrong (the text is quoted in the message): kind invalid with net::check_host_port's
/// message when the text is wrong as such, kind unavailable "cannot resolve …" when only
/// the world says no.
Expected<boost::asio::ip::udp::endpoint> resolve_udp_endpoint(std::string_view text);

/// "127.0.0.1:47830", "[::1]:47830".
std::string to_string(const boost::asio::ip::udp::endpoint& ep);

}  // namespace rimu::publish
