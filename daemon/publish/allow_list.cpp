#include "daemon/publish/allow_list.hpp"

#include <stdexcept>

namespace rimu::publish {

AllowList AllowList::parse(const std::vector<std::string>& entries) {
  AllowList list;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    try {
      list.prefixes_.push_back(Cidr::parse(entries[i]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("/publish/allow/" + std::to_string(i) + ": " + e.what());
    }
  }
  return list;
}

bool AllowList::allows(const boost::asio::ip::address& a) const {
  for (const Cidr& c : prefixes_)
    if (c.contains(a)) return true;
  return false;
}

}  // namespace rimu::publish
