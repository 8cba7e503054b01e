#pragma once
// One edge of the reed switch, already mapped to device time.
#include <cstdint>

#include "core/device_time.hpp"

namespace rimu {

/// A change of the reed switch's state. Whatever the source (bridge frame, GPIO line,
/// modem status line), its time is device time [ns], like ImuSample::t_ns.
struct ReedEdge {
  DeviceNs t_ns = 0;        ///< device time of the edge [ns]
  bool closed = false;      ///< switch state after the edge: true = closed (magnet present)
  std::uint32_t lost_before = 0;  ///< edges the source knows it lost just before this one (seq gap)
};

}  // namespace rimu
