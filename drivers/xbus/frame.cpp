#include "drivers/xbus/frame.hpp"

#include "drivers/xbus/byte_order.hpp"

namespace rimu::xbus {

const char* to_string(FrameError error) {
  switch (error) {
    case FrameError::none: return "none";
    case FrameError::invalid_preamble: return "invalid_preamble";
    case FrameError::incomplete_header: return "incomplete_header";
    case FrameError::invalid_payload_length: return "invalid_payload_length";
    case FrameError::incomplete_payload: return "incomplete_payload";
    case FrameError::missing_checksum: return "missing_checksum";
    case FrameError::invalid_checksum: return "invalid_checksum";
  }
  return "unknown";
}

std::uint8_t compute_checksum(std::uint8_t bid, std::uint8_t mid,
                              std::span<const std::uint8_t> payload) {
  const std::size_t n = payload.size();
  std::uint8_t s = static_cast<std::uint8_t>(bid + mid);
  if (n > max_standard_payload) {
    s = static_cast<std::uint8_t>(s + extended_length + (n >> 8) + (n & 0xFF));
  } else {
    s = static_cast<std::uint8_t>(s + n);
  }
  s = static_cast<std::uint8_t>(s + byte_sum(payload.data(), n));
  return static_cast<std::uint8_t>(0x100 - s);
}

FrameError decode_frame(std::span<const std::uint8_t> bytes, Frame& out, std::size_t max_payload) {
  if (bytes.empty() || bytes[0] != preamble) return FrameError::invalid_preamble;
  if (bytes.size() < standard_header_size) return FrameError::incomplete_header;
  std::size_t header = standard_header_size;
  std::size_t len = bytes[3];
  if (len == extended_length) {
    if (bytes.size() < extended_header_size) return FrameError::incomplete_header;
    header = extended_header_size;
    len = load_be16(&bytes[4]);
  }
  if (len > max_payload) return FrameError::invalid_payload_length;
  if (bytes.size() < header + len) return FrameError::incomplete_payload;
  if (bytes.size() < header + len + 1) return FrameError::missing_checksum;
  const std::size_t total = header + len + 1;
  if (byte_sum(bytes.data() + 1, total - 1) != 0) return FrameError::invalid_checksum;
  out.offset = 0;
  out.bid = bytes[1];
  out.mid = bytes[2];
  out.payload = bytes.subspan(header, len);
  out.bytes = bytes.first(total);
  return FrameError::none;
}

}  // namespace rimu::xbus
