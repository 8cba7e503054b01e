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

}  // namespace rimu
