#pragma once
// publish.allow: the sources the control socket serves, as CIDR prefixes
// ("127.0.0.0/8", "::1/128", or a bare address meaning one host). Sources outside get
// nothing at all — no reply, no error.
#include <boost/asio/ip/address.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rimu::publish {

/// One prefix. IPv4-mapped IPv6 sources (::ffff:a.b.c.d, as a dual-stack socket sees
/// IPv4 clients) are matched as the IPv4 address they carry.
class Cidr {
 public:
  /// Parses "ADDR/LEN" or "ADDR". Throws std::invalid_argument with a short reason.
  static Cidr parse(std::string_view text);

  bool contains(const boost::asio::ip::address& a) const;
  std::string to_string() const;

 private:
  bool v4_ = true;
  std::array<std::uint8_t, 16> bytes_{};  ///< network address (4 or 16 bytes used)
  unsigned prefix_ = 0;                   ///< bits
};

/// The whole list. Empty: no source is served.
class AllowList {
 public:
  AllowList() = default;
  /// Parses every entry; throws std::invalid_argument naming the entry's index and text.
  static AllowList parse(const std::vector<std::string>& entries);

  bool allows(const boost::asio::ip::address& a) const;
  std::size_t size() const { return prefixes_.size(); }

 private:
  std::vector<Cidr> prefixes_;
};

}  // namespace rimu::publish
