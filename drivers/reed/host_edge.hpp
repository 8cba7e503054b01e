#pragma once
// A reed-switch edge stamped with a host clock (GPIO line, serial modem line), and its
// mapping onto the device's time axis.
#include "core/clock/device_clock_model.hpp"
#include "core/reed_edge.hpp"

#include <cstdint>
#include <optional>

namespace rimu::reed {

/// An edge as a host-side source saw it.
struct HostEdge {
  std::int64_t host_ns = 0;       ///< host time of the edge [ns], CLOCK_MONOTONIC unless configured otherwise
  bool closed = false;            ///< switch state after the edge
  std::uint32_t lost_before = 0;  ///< edges the source knows it missed just before this one
};

/// The edge in device time, through the clock model fed with the samples' arrivals on
/// the same host clock. nullopt while the model has seen no sample yet.
std::optional<ReedEdge> to_reed_edge(const HostEdge& edge, const clock::DeviceClockModel& model);

}  // namespace rimu::reed
