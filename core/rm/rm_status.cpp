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

}  // namespace rimu
