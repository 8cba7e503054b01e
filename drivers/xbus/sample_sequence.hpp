#pragma once
// PacketCounter and SampleTimeFine continuity of an MTData2 stream.
#include <algorithm>
#include <cstdint>

#include "core/device_time.hpp"

namespace rimu::xbus {

/**
 * @brief Follows a stream's PacketCounter and SampleTimeFine from frame to frame.
 *
 * A value type on purpose: the decoder's fast path copies it into locals for a run of
 * frames (so the compiler keeps it in registers) and writes it back afterwards.
 */
struct SampleSequence {
  bool have_time = false;
  std::uint32_t last_stf = 0;     ///< last SampleTimeFine
  std::uint64_t stf_epoch = 0;    ///< 2^32 * wraps so far
  DeviceNs last_t_ns = 0;         ///< device time of the last timed MTData2 [ns]
  bool have_counter = false;
  std::uint16_t last_counter = 0;

  std::uint64_t lost_samples = 0;      ///< PacketCounter gaps (mod 2^16), summed
  std::uint64_t time_wraps = 0;        ///< SampleTimeFine wraps past 2^32
  std::uint64_t time_regressions = 0;  ///< backward steps that are no wrap

  /// Counts the samples a PacketCounter gap says are missing.
  void note_counter(std::uint16_t c) {
    if (have_counter) lost_samples += static_cast<std::uint16_t>(c - last_counter - 1);
    have_counter = true;
    last_counter = c;
  }

  /// Unwraps SampleTimeFine past 2^32 (a step back by more than half the range is a wrap);
  /// returns the device time = unwrapped SampleTimeFine × 100 000 [ns], exact. A step back that is no wrap (the
  /// device restarted, or a damaged frame) also drops the PacketCounter's reference: a
  /// restarted device counts from 0 again, and that jump is no lost sample. Call it before
  /// note_counter() for the same frame.
  DeviceNs note_time(std::uint32_t stf) {
    if (have_time && stf < last_stf) {
      if (last_stf - stf > 0x80000000u) {
        stf_epoch += std::uint64_t{1} << 32;
        ++time_wraps;
      } else {
        ++time_regressions;
        have_counter = false;
      }
    }
    have_time = true;
    last_stf = stf;
    // Saturates past 2^63 ns (292 years of ticks, 21 474 wraps).
    last_t_ns = from_sample_time_fine(static_cast<std::int64_t>(std::min<std::uint64_t>(stf_epoch + stf, INT64_MAX)));
    return last_t_ns;
  }
};

}  // namespace rimu::xbus
