#pragma once
// A set of the published streams, as a subscription or a static destination asks for.
// The streams and their names are config/stream_names.hpp's (one table, which the config
// schema and rimuctl read too). `imu_raw` is sent only to those that name it: it is not
// in the default set.
#include <cstdint>
#include <string>

#include "config/stream_names.hpp"

namespace rimu::publish {

using config::all_streams;
using config::parse_stream;
using config::Stream;
using config::to_string;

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
