#pragma once
// Encoding of complete Xbus frames (preamble, length form and checksum chosen for you).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/xbus/frame.hpp"

namespace rimu::xbus {

/// Largest payload the 2-byte extended length can describe.
inline constexpr std::size_t max_encodable_payload = 0xFFFF;

/// Bytes of a complete frame carrying `payload_size` bytes (header, data, checksum).
constexpr std::size_t frame_size(std::size_t payload_size) {
  return (payload_size > max_standard_payload ? extended_header_size : standard_header_size) +
         payload_size + 1;
}

/**
 * @brief Appends one complete frame `FA BID MID LEN DATA CS` to `out`.
 *
 * Payloads up to 254 bytes use the 1-byte length, longer ones the extended form
 * (LEN = 0xFF + 2-byte big-endian length).
 *
 * @throws std::length_error if the payload is longer than max_encodable_payload
 */
void append_frame(std::vector<std::uint8_t>& out, std::uint8_t mid,
                  std::span<const std::uint8_t> payload, std::uint8_t bid = master_bid);

/// A complete frame as a new vector (see append_frame()).
std::vector<std::uint8_t> make_frame(std::uint8_t mid, std::span<const std::uint8_t> payload = {},
                                     std::uint8_t bid = master_bid);

}  // namespace rimu::xbus
