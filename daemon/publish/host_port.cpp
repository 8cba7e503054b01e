#include "daemon/publish/host_port.hpp"

#include <boost/asio/io_context.hpp>

#include <stdexcept>

namespace rimu::publish {

namespace asio = boost::asio;
using asio::ip::udp;

udp::endpoint resolve_udp_endpoint(std::string_view text) {
  const std::string bad = net::validate_host_port(text);
  if (!bad.empty()) throw std::invalid_argument(bad);
  std::string error;
  const std::optional<HostPort> hp = parse_host_port(text, error);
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
