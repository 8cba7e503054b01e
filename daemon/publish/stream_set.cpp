#include "daemon/publish/stream_set.hpp"

namespace rimu::publish {

std::string StreamSet::to_string() const {
  std::string s;
  for (Stream x : all_streams) {
    if (!has(x)) continue;
    if (!s.empty()) s += ',';
    s += config::to_string(x);
  }
  return s;
}

}  // namespace rimu::publish
