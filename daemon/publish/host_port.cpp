#include "daemon/publish/host_port.hpp"

#include <boost/asio/io_context.hpp>

namespace rimu::publish {

namespace asio = boost::asio;
using asio::ip::udp;

Expected<udp::endpoint> resolve_udp_endpoint(std::string_view text) {
  if (const Expected<void> ok = net::check_host_port(text); !ok) return Error{ErrorKind::invalid, "", ok.error().message};
  const Expected<net::HostPort> hp = net::read_host_port(text);  // checked above
  boost::system::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(hp->host, ec);
  if (!ec) return udp::endpoint(addr, hp->port);
  asio::io_context io;
  udp::resolver resolver(io);
  const auto results = resolver.resolve(hp->host, std::to_string(hp->port), ec);
  if (ec || results.empty()) {
    std::string why = "\"";  // appended, not +: GCC 12 warns (-Wrestrict) falsely on the + chain
    why.append(text).append("\": cannot resolve ").append(hp->host);
    if (ec) why.append(": ").append(ec.message());
    return Error{ErrorKind::unavailable, "", why};
  }
  return results.begin()->endpoint();
}

std::string to_string(const udp::endpoint& ep) {
  const std::string a = ep.address().to_string();
  return (ep.address().is_v6() ? "[" + a + "]" : a) + ":" + std::to_string(ep.port());
}

}  // namespace rimu::publish
