#include "core/rm/rm_status.hpp"

namespace rimu {

const char* to_string(RmState state) {
  switch (state) {
    case RmState::locked: return "locked";
    case RmState::spinup: return "spinup";
    case RmState::rotating: return "rotating";
    case RmState::stalled: return "stalled";
    case RmState::lost: return "lost";
  }
  return "locked";
}

const char* to_string(VehicleState state) {
  switch (state) {
    case VehicleState::unknown: return "unknown";
    case VehicleState::standing: return "standing";
    case VehicleState::moving: return "moving";
  }
  return "unknown";
}

RmCounters& operator+=(RmCounters& a, const RmCounters& b) {
  static_assert(sizeof(RmCounters) == 16 * sizeof(std::uint64_t), "a counter was added: add it here too");
  a.samples += b.samples;
  a.edges += b.edges;
  a.edges_ok += b.edges_ok;
  a.edges_debounced += b.edges_debounced;
  a.closures_missed += b.closures_missed;
  a.closures_spurious += b.closures_spurious;
  a.edges_lost += b.edges_lost;
  a.tracking_lost += b.tracking_lost;
  a.outputs += b.outputs;
  a.closures_rejected += b.closures_rejected;
  a.samples_nonfinite += b.samples_nonfinite;
  a.samples_out_of_order += b.samples_out_of_order;
  a.edges_out_of_order += b.edges_out_of_order;
  a.samples_clipped += b.samples_clipped;
  a.gaps += b.gaps;
  a.buffer_overflows += b.buffer_overflows;
  return a;
}

}  // namespace rimu
