#include "daemon/publish/reply_budget.hpp"

namespace rimu::publish {

std::string first_fitting(std::initializer_list<std::string> candidates, std::size_t request_bytes) {
  for (const std::string& c : candidates)
    if (!c.empty() && reply_fits(c.size(), request_bytes)) return c;
  return {};
}

}  // namespace rimu::publish
