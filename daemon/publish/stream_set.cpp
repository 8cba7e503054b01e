#include "daemon/publish/stream_set.hpp"

namespace rimu::publish {

const char* to_string(Stream s) {
  switch (s) {
    case Stream::imu: return "imu";
    case Stream::status: return "status";
    case Stream::event: return "event";
    case Stream::imu_raw: return "imu_raw";
  }
  return "?";
}

std::optional<Stream> parse_stream(std::string_view name) {
  if (name == "imu") return Stream::imu;
  if (name == "status") return Stream::status;
  if (name == "event") return Stream::event;
  if (name == "imu_raw") return Stream::imu_raw;
  return std::nullopt;
}

std::string StreamSet::to_string() const {
  std::string s;
  for (Stream x : all_streams) {
    if (!has(x)) continue;
    if (!s.empty()) s += ',';
    s += publish::to_string(x);
  }
  return s;
}

}  // namespace rimu::publish
