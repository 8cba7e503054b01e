#include "drivers/net/host_port.hpp"

#include <boost/asio/ip/address.hpp>

#include <algorithm>
#include <charconv>

namespace rimu::net {

namespace ip = boost::asio::ip;

std::optional<HostPort> parse_host_port(std::string_view text, std::string& error) {
  HostPort hp;
  std::string_view port_text;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos) {
      error = "unbalanced '['";
      return std::nullopt;
    }
    hp.host = std::string(text.substr(1, close - 1));
    if (close + 1 >= text.size() || text[close + 1] != ':') {
      error = "expected ]:PORT";
      return std::nullopt;
    }
    port_text = text.substr(close + 2);
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) {
      error = "expected HOST:PORT";
      return std::nullopt;
    }
    if (text.find(':') != colon) {
      error = "an IPv6 address needs brackets: [ADDR]:PORT";
      return std::nullopt;
    }
    hp.host = std::string(text.substr(0, colon));
    port_text = text.substr(colon + 1);
  }
  if (hp.host.empty()) {
    error = "empty host";
    return std::nullopt;
  }
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port < 1 ||
      port > 65535) {
    error = "port must be 1-65535";
    return std::nullopt;
  }
  hp.port = static_cast<std::uint16_t>(port);
  return hp;
}

std::string validate_host_port(std::string_view text) {
  const std::string quoted = "\"" + std::string(text) + "\": ";
  std::string error;
  const std::optional<HostPort> hp = parse_host_port(text, error);
  if (!hp) return quoted + error;
  boost::system::error_code ec;
  if (text.front() == '[') {
    (void)ip::make_address(hp->host, ec);
    if (ec) return quoted + hp->host + " is not an IP address (brackets hold a literal)";
    return {};
  }
  const bool numeric = std::all_of(hp->host.begin(), hp->host.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
  if (numeric) {
    (void)ip::make_address_v4(hp->host, ec);
    if (ec) return quoted + hp->host + " is not an IPv4 address (a.b.c.d, each 0-255)";
  }
  return {};
}

}  // namespace rimu::net
