#include "daemon/publish/host_port.hpp"

#include <boost/asio/io_context.hpp>

#include <stdexcept>

namespace rimu::publish {

namespace asio = boost::asio;
using asio::ip::udp;

udp::endpoint resolve_udp_endpoint(std::string_view text) {
  if (const Expected<void> ok = net::check_host_port(text); !ok) throw std::invalid_argument(ok.error().message);
  const Expected<net::HostPort> hp = net::read_host_port(text);  // checked above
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
