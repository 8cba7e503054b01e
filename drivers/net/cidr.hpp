#pragma once
// A CIDR prefix as publish.allow writes it ("127.0.0.0/8", "::1/128", or a bare address
// meaning one host): parsed without the world, matched against source addresses.
#include <boost/asio/ip/address.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/expected.hpp"

namespace rimu::net {

/// One prefix. IPv4-mapped IPv6 sources (::ffff:a.b.c.d, as a dual-stack socket sees
/// IPv4 clients) are matched as the IPv4 address they carry.
class Cidr {
 public:
  /// Parses "ADDR/LEN" or "ADDR"; else an Error with a short reason (no pointer: the
  /// caller names the key).
  static Expected<Cidr> read(std::string_view text);

  bool contains(const boost::asio::ip::address& a) const;
  std::string to_string() const;

 private:
  bool v4_ = true;
  std::array<std::uint8_t, 16> bytes_{};  ///< network address (4 or 16 bytes used)
  unsigned prefix_ = 0;                   ///< bits
};

}  // namespace rimu::net
