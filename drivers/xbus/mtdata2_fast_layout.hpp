#pragma once
// A shortcut for the MTData2 layout a streaming device repeats frame after frame.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/xbus/mtdata2.hpp"

namespace rimu::xbus {

/**
 * @brief Decodes a repeated MTData2 layout by fixed offsets, skipping the item walk.
 *
 * A device sends the same items in the same order every frame, so the XDI and size bytes
 * stand at the same offsets. learn() records them from a payload that decode_mtdata2()
 * accepted, when the payload holds only the items the ingest needs (PacketCounter,
 * SampleTimeFine, StatusWord, and Acceleration / RateOfTurn or their HR forms in float32).
 * decode() then checks the payload's size and every recorded header byte and reads the
 * values straight from their offsets; anything that differs returns false, and the caller
 * uses decode_mtdata2(). The result is the same Mtdata2Sample decode_mtdata2() gives.
 */
class Mtdata2FastLayout {
 public:
  /// Records the layout of `payload`, decoded as `decoded`; false (and no layout) when the
  /// payload has an item the fast path does not read.
  bool learn(std::span<const std::uint8_t> payload, const Mtdata2Sample& decoded);

  /// Decodes `payload` if it has the recorded layout; `out` must hold the sample decoded
  /// from the payload that taught the layout (its other fields stay as they are).
  bool decode(std::span<const std::uint8_t> payload, Mtdata2Sample& out) const;

  bool active() const { return size_ != 0; }
  void reset() { size_ = 0; }

 private:
  enum Slot : std::uint8_t { counter, time, status, acc, acc_hr, gyr, gyr_hr, slot_count };
  static constexpr std::uint16_t none = 0xFFFF;
  std::size_t size_ = 0;                       ///< payload size; 0: nothing learned
  std::array<std::uint16_t, slot_count> at_{};  ///< offset of each item's XDI, or none
  std::array<std::uint8_t, 3 * slot_count> header_{};  ///< XDI (2) + size (1) per slot
};

}  // namespace rimu::xbus
