#include "core/sim/sim_types.hpp"

namespace rimu::sim {

const char* to_string(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::initial: return "initial";
    case EdgeKind::closure: return "closure";
    case EdgeKind::bounce: return "bounce";
    case EdgeKind::spurious: return "spurious";
  }
  return "closure";
}

}  // namespace rimu::sim
