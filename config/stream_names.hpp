#pragma once
// The published streams' names (INTERFACES.md "Messages", "Further contract"), each once:
// what publish.destination_streams, a subscribe request's "streams" and rimuctl watch
// --streams accept. `imu_raw` (every device sample as reported) goes only to those that
// name it: it is not in the default set. (daemon/publish/stream_set.hpp: sets of them.)
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rimu::config {

/// One stream of messages (a bit of a StreamSet).
enum class Stream : std::uint8_t { imu = 1, status = 2, event = 4, imu_raw = 8 };

/// Every stream and its name, in the order lists print them.
inline constexpr std::array<std::pair<Stream, std::string_view>, 4> stream_table{{
    {Stream::imu, "imu"},
    {Stream::status, "status"},
    {Stream::event, "event"},
    {Stream::imu_raw, "imu_raw"},
}};

/// The names alone, in the table's order.
inline constexpr std::array<std::string_view, stream_table.size()> stream_names{
    stream_table[0].second, stream_table[1].second, stream_table[2].second, stream_table[3].second};

/// Every stream, in the table's order.
inline constexpr std::array<Stream, stream_table.size()> all_streams{
    stream_table[0].first, stream_table[1].first, stream_table[2].first, stream_table[3].first};

/// "imu" | "status" | "event" | "imu_raw".
const char* to_string(Stream s);
/// The stream named `name` (exactly, lower case), or nullopt.
std::optional<Stream> parse_stream(std::string_view name);
/// The names of the default set, every stream but imu_raw: {"imu", "status", "event"}.
std::vector<std::string> default_stream_names();
/// "imu, status, event, imu_raw" (for messages).
std::string stream_name_list();

}  // namespace rimu::config
