#include "config/stream_names.hpp"

namespace rimu::config {

const char* to_string(Stream s) {
  for (const auto& [stream, name] : stream_table)
    if (stream == s) return name.data();  // the literals are NUL-terminated
  return "?";
}

std::optional<Stream> parse_stream(std::string_view name) {
  for (const auto& [stream, n] : stream_table)
    if (n == name) return stream;
  return std::nullopt;
}

std::vector<std::string> default_stream_names() {
  std::vector<std::string> names;
  for (const auto& [stream, name] : stream_table)
    if (stream != Stream::imu_raw) names.emplace_back(name);
  return names;
}

std::string stream_name_list() {
  std::string list;
  for (const std::string_view name : stream_names) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

}  // namespace rimu::config
