#include "drivers/xbus/frame_writer.hpp"

#include <stdexcept>

namespace rimu::xbus {

void append_frame(std::vector<std::uint8_t>& out, std::uint8_t mid,
                  std::span<const std::uint8_t> payload, std::uint8_t bid) {
  const std::size_t n = payload.size();
  if (n > max_encodable_payload) throw std::length_error("xbus: payload longer than 65535 bytes");
  const std::size_t start = out.size();
  out.resize(start + frame_size(n));
  std::uint8_t* p = out.data() + start;
  *p++ = preamble;
  *p++ = bid;
  *p++ = mid;
  if (n > max_standard_payload) {
    *p++ = extended_length;
    *p++ = static_cast<std::uint8_t>(n >> 8);
    *p++ = static_cast<std::uint8_t>(n);
  } else {
    *p++ = static_cast<std::uint8_t>(n);
  }
  for (std::uint8_t b : payload) *p++ = b;
  *p = compute_checksum(bid, mid, payload);
}

std::vector<std::uint8_t> make_frame(std::uint8_t mid, std::span<const std::uint8_t> payload,
                                     std::uint8_t bid) {
  std::vector<std::uint8_t> out;
  out.reserve(frame_size(payload.size()));
  append_frame(out, mid, payload, bid);
  return out;
}

}  // namespace rimu::xbus
