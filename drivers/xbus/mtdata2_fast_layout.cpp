#include "drivers/xbus/mtdata2_fast_layout.hpp"

#include <bit>
#include <cstring>

#include "drivers/xbus/byte_order.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {
namespace {

Eigen::Vector3d load_f32x3(const std::uint8_t* p) {
  return {static_cast<double>(std::bit_cast<float>(load_be32(p))),
          static_cast<double>(std::bit_cast<float>(load_be32(p + 4))),
          static_cast<double>(std::bit_cast<float>(load_be32(p + 8)))};
}

}  // namespace

bool Mtdata2FastLayout::learn(std::span<const std::uint8_t> payload, const Mtdata2Sample& decoded) {
  size_ = 0;
  at_.fill(none);
  const std::uint8_t* p = payload.data();
  for (std::size_t i = 0; i + 3 <= payload.size();) {
    const std::uint16_t x = load_be16(p + i);
    const std::size_t size = p[i + 2];
    Slot slot;
    std::size_t want;
    switch (x) {  // exact XDIs: precision float32, ENU (the frame bits matter to nothing here)
      case xdi::packet_counter: slot = counter, want = 2; break;
      case xdi::sample_time_fine: slot = time, want = 4; break;
      case xdi::status_word: slot = status, want = 4; break;
      case xdi::acceleration: slot = acc, want = 12; break;
      case xdi::acceleration_hr: slot = acc_hr, want = 12; break;
      case xdi::rate_of_turn: slot = gyr, want = 12; break;
      case xdi::rate_of_turn_hr: slot = gyr_hr, want = 12; break;
      default: return false;
    }
    if (size != want || at_[slot] != none || i > 0xFFF0) return false;
    at_[slot] = static_cast<std::uint16_t>(i);
    std::memcpy(&header_[3 * slot], p + i, 3);
    i += 3 + size;
  }
  // Only a payload the full decoder took, and whose fields it set as the slots say.
  if ((at_[counter] != none) != decoded.packet_counter.has_value() ||
      (at_[time] != none) != decoded.sample_time_fine.has_value() ||
      (at_[acc] != none) != decoded.acceleration.has_value() ||
      (at_[gyr] != none) != decoded.rate_of_turn.has_value()) {
    return false;
  }
  size_ = payload.size();
  return true;
}

bool Mtdata2FastLayout::decode(std::span<const std::uint8_t> payload, Mtdata2Sample& out) const {
  if (size_ == 0 || payload.size() != size_) return false;
  const std::uint8_t* p = payload.data();
  for (std::size_t k = 0; k < slot_count; ++k) {
    if (at_[k] != none && std::memcmp(p + at_[k], &header_[3 * k], 3) != 0) return false;
  }
  if (at_[counter] != none) out.packet_counter = load_be16(p + at_[counter] + 3);
  if (at_[time] != none) out.sample_time_fine = load_be32(p + at_[time] + 3);
  if (at_[status] != none) out.status_word = load_be32(p + at_[status] + 3);
  if (at_[acc] != none) out.acceleration = load_f32x3(p + at_[acc] + 3);
  if (at_[acc_hr] != none) out.acceleration_hr = load_f32x3(p + at_[acc_hr] + 3);
  if (at_[gyr] != none) out.rate_of_turn = load_f32x3(p + at_[gyr] + 3);
  if (at_[gyr_hr] != none) out.rate_of_turn_hr = load_f32x3(p + at_[gyr_hr] + 3);
  return true;
}

}  // namespace rimu::xbus
