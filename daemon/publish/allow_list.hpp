#pragma once
// publish.allow: the sources the control socket serves, as CIDR prefixes
// ("127.0.0.0/8", "::1/128", or a bare address meaning one host). Sources outside get
// nothing at all — no reply, no error.
#include <boost/asio/ip/address.hpp>

#include <string>
#include <vector>

#include "core/expected.hpp"
#include "drivers/net/cidr.hpp"

namespace rimu::publish {

/// The whole list. Empty: no source is served.
class AllowList {
 public:
  AllowList() = default;
  /// Parses every entry; else the first bad one's Error (kind invalid, pointer
  /// "/publish/allow/N", the message naming its text).
  static Expected<AllowList> parse(const std::vector<std::string>& entries);

  bool allows(const boost::asio::ip::address& a) const;
  std::size_t size() const { return prefixes_.size(); }

 private:
  std::vector<net::Cidr> prefixes_;  ///< drivers/net: parsed without the world, so the config checks them too
};

}  // namespace rimu::publish
