#include "daemon/publish/host_port.hpp"

#include <boost/asio/io_context.hpp>

#include <charconv>
#include <stdexcept>

namespace rimu::publish {

namespace asio = boost::asio;
using asio::ip::udp;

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

udp::endpoint resolve_udp_endpoint(std::string_view text) {
  std::string error;
  const std::optional<HostPort> hp = parse_host_port(text, error);
  if (!hp) throw std::invalid_argument("\"" + std::string(text) + "\": " + error);
  boost::system::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(hp->host, ec);
  if (!ec) return udp::endpoint(addr, hp->port);
  asio::io_context io;
  udp::resolver resolver(io);
  const auto results = resolver.resolve(hp->host, std::to_string(hp->port), ec);
  if (ec || results.empty()) {
    throw std::invalid_argument("\"" + std::string(text) + "\": cannot resolve " + hp->host +
                                (ec ? ": " + ec.message() : std::string()));
  }
  return results.begin()->endpoint();
}

std::string to_string(const udp::endpoint& ep) {
  const std::string a = ep.address().to_string();
  return (ep.address().is_v6() ? "[" + a + "]" : a) + ":" + std::to_string(ep.port());
}

}  // namespace rimu::publish
