#include "core/output.hpp"

namespace rimu {

const char* to_string(RmMode mode) {
  switch (mode) {
    case RmMode::paper: return "paper";
    case RmMode::increment: return "increment";
    case RmMode::continuous: return "continuous";
  }
  return "increment";
}

}  // namespace rimu
