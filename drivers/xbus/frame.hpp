#pragma once
// The Xbus frame: FA | BID | MID | LEN [| LENH LENL] | DATA | CS (XBUS.md "Framing").
#include <cstddef>
#include <cstdint>
#include <span>

namespace rimu::xbus {

inline constexpr std::uint8_t preamble = 0xFA;        ///< first byte of every frame
inline constexpr std::uint8_t master_bid = 0xFF;      ///< BID of messages to/from the master
inline constexpr std::uint8_t extended_length = 0xFF; ///< LEN value announcing a 2-byte length
inline constexpr std::size_t max_standard_payload = 254;  ///< largest payload LEN can hold
inline constexpr std::size_t default_max_payload = 2048;  ///< largest payload a device sends
inline constexpr std::size_t standard_header_size = 4;    ///< FA BID MID LEN
inline constexpr std::size_t extended_header_size = 6;    ///< FA BID MID FF LENH LENL

/**
 * @brief One checksum-valid Xbus message, viewed in place.
 *
 * The spans point into the parser's input chunk or its internal buffer and are valid only
 * during the callback that receives the frame: copy what must outlive it.
 */
struct Frame {
  std::uint64_t offset = 0;               ///< stream offset of the frame's 0xFA
  std::uint8_t bid = master_bid;          ///< bus identifier
  std::uint8_t mid = 0;                   ///< message identifier
  std::span<const std::uint8_t> payload;  ///< DATA (LEN bytes)
  std::span<const std::uint8_t> bytes;    ///< the whole frame, FA through CS
};

/// Why bytes at a position are not a frame (for the one-shot decode_frame()).
enum class FrameError {
  none,                    ///< a valid frame
  invalid_preamble,        ///< the first byte is not 0xFA
  incomplete_header,       ///< fewer bytes than the (standard or extended) header
  invalid_payload_length,  ///< the length is above the configured maximum
  incomplete_payload,      ///< the input ends inside DATA
  missing_checksum,        ///< the input ends right before CS
  invalid_checksum,        ///< BID..CS do not sum to 0 mod 256
};

/// A stable lower-case name for an error ("invalid_checksum", ...).
const char* to_string(FrameError error);

/// The checksum byte that makes BID + MID + length bytes + payload + CS == 0 mod 256.
std::uint8_t compute_checksum(std::uint8_t bid, std::uint8_t mid,
                              std::span<const std::uint8_t> payload);

/// Sum of `bytes` mod 256 (a frame's BID..CS sum to 0).
inline std::uint8_t byte_sum(const std::uint8_t* bytes, std::size_t n) {
  std::uint8_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s = static_cast<std::uint8_t>(s + bytes[i]);
  return s;
}

/**
 * @brief Decodes exactly one frame that starts at bytes[0] (no search, no resync).
 *
 * @param bytes       input that should begin with 0xFA; bytes after the frame are ignored
 * @param out         filled when the result is FrameError::none (offset 0)
 * @param max_payload largest accepted payload length
 * @return FrameError::none or the first problem found
 */
FrameError decode_frame(std::span<const std::uint8_t> bytes, Frame& out,
                        std::size_t max_payload = default_max_payload);

}  // namespace rimu::xbus
