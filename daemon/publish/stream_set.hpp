#pragma once
// The three published streams (INTERFACES.md "Messages") and a set of them, as a
// subscription or a static destination asks for.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rimu::publish {

/// One stream of messages.
enum class Stream : std::uint8_t { imu = 1, status = 2, event = 4 };

/// "imu" | "status" | "event".
const char* to_string(Stream s);
/// The stream named `name`, or nullopt.
std::optional<Stream> parse_stream(std::string_view name);

/// A set of streams (a value type: three bits).
class StreamSet {
 public:
  constexpr StreamSet() = default;
  static constexpr StreamSet all() { return StreamSet(7); }

  constexpr bool has(Stream s) const { return (bits_ & static_cast<std::uint8_t>(s)) != 0; }
  constexpr void add(Stream s) { bits_ = static_cast<std::uint8_t>(bits_ | static_cast<std::uint8_t>(s)); }
  constexpr bool empty() const { return bits_ == 0; }
  /// "imu,status,event" (in that order; "" when empty).
  std::string to_string() const;

  friend constexpr bool operator==(StreamSet, StreamSet) = default;

 private:
  constexpr explicit StreamSet(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_ = 0;
};

}  // namespace rimu::publish
