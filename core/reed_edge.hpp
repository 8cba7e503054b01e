#pragma once
// One edge of the reed switch, already mapped to device time.
#include <cstdint>

namespace rimu {

/// A change of the reed switch's state. Whatever the source (bridge frame, GPIO line,
/// modem status line), its time is in device seconds, like ImuSample::t.
struct ReedEdge {
  double t = 0.0;           ///< device time of the edge [s]
  bool closed = false;      ///< switch state after the edge: true = closed (magnet present)
  std::uint32_t lost_before = 0;  ///< edges the source knows it lost just before this one (seq gap)
};

}  // namespace rimu
