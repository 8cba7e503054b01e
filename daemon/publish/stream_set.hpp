#pragma once
// The published streams (INTERFACES.md "Messages", "Further contract") and a set of them,
// as a subscription or a static destination asks for. `imu_raw` (every device sample as
// reported) is sent only to those that name it: it is not in the default set.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rimu::publish {

/// One stream of messages.
enum class Stream : std::uint8_t { imu = 1, status = 2, event = 4, imu_raw = 8 };

/// Every stream, in the order StreamSet::to_string lists them.
inline constexpr Stream all_streams[] = {Stream::imu, Stream::status, Stream::event, Stream::imu_raw};

/// "imu" | "status" | "event" | "imu_raw".
const char* to_string(Stream s);
/// The stream named `name`, or nullopt.
std::optional<Stream> parse_stream(std::string_view name);

/// A set of streams (a value type: four bits).
class StreamSet {
 public:
  constexpr StreamSet() = default;
  /// The default of a subscription and of the static destinations: imu, status, event
  /// (not imu_raw, which must be named).
  static constexpr StreamSet all() { return StreamSet(7); }

  constexpr bool has(Stream s) const { return (bits_ & static_cast<std::uint8_t>(s)) != 0; }
  constexpr void add(Stream s) { bits_ = static_cast<std::uint8_t>(bits_ | static_cast<std::uint8_t>(s)); }
  constexpr bool empty() const { return bits_ == 0; }
  /// Both sets' streams.
  constexpr StreamSet operator|(StreamSet o) const { return StreamSet(static_cast<std::uint8_t>(bits_ | o.bits_)); }
  /// "imu,status,event,imu_raw" (in that order; "" when empty).
  std::string to_string() const;

  friend constexpr bool operator==(StreamSet, StreamSet) = default;

 private:
  constexpr explicit StreamSet(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_ = 0;
};

}  // namespace rimu::publish
