#include "daemon/publish/allow_list.hpp"

namespace rimu::publish {

Expected<AllowList> AllowList::parse(const std::vector<std::string>& entries) {
  AllowList list;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Expected<net::Cidr> c = net::Cidr::read(entries[i]);
    if (!c) return Error{ErrorKind::invalid, "/publish/allow/" + std::to_string(i), c.error().message};
    list.prefixes_.push_back(*c);
  }
  return list;
}

bool AllowList::allows(const boost::asio::ip::address& a) const {
  for (const net::Cidr& c : prefixes_)
    if (c.contains(a)) return true;
  return false;
}

}  // namespace rimu::publish
