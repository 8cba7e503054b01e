#include "drivers/net/host_port.hpp"

#include <boost/asio/ip/address.hpp>

#include <algorithm>
#include <charconv>

namespace rimu::net {

namespace ip = boost::asio::ip;

namespace {
Error bad(std::string message) { return Error{ErrorKind::invalid, "", std::move(message)}; }
}  // namespace

Expected<HostPort> read_host_port(std::string_view text) {
  HostPort hp;
  std::string_view port_text;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos) return bad("unbalanced '['");
    hp.host = std::string(text.substr(1, close - 1));
    if (close + 1 >= text.size() || text[close + 1] != ':') return bad("expected ]:PORT");
    port_text = text.substr(close + 2);
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) return bad("expected HOST:PORT");
    if (text.find(':') != colon) return bad("an IPv6 address needs brackets: [ADDR]:PORT");
    hp.host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
  }
  if (hp.host.empty()) return bad("empty host");
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port < 1 ||
      port > 65535)
    return bad("port must be 1-65535");
  hp.port = static_cast<std::uint16_t>(port);
  return hp;
}

Expected<void> check_host_port(std::string_view text) {
  std::string quoted = "\"";  // not "\"" + std::string(text): GCC 12 warns of a false overlap there (-Wrestrict)
  quoted.append(text).append("\": ");
  const Expected<HostPort> hp = read_host_port(text);
  if (!hp) return bad(quoted + hp.error().message);
  boost::system::error_code ec;
  if (text.front() == '[') {
    (void)ip::make_address(hp->host, ec);
    if (ec) return bad(quoted + hp->host + " is not an IP address (brackets hold a literal)");
    return {};
  }
  const bool numeric = std::all_of(hp->host.begin(), hp->host.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
  if (numeric) {
    (void)ip::make_address_v4(hp->host, ec);
    if (ec) return bad(quoted + hp->host + " is not an IPv4 address (a.b.c.d, each 0-255)");
  }
  return {};
}

}  // namespace rimu::net
