#include "daemon/live_summary.hpp"

#include <fmt/format.h>

#include "core/rm/rm_status.hpp"

namespace rimu {

std::string LiveSummary::describe() const {
  const bool up = link_up.load(std::memory_order_relaxed);
  const int s = state.load(std::memory_order_relaxed);
  const char* st = !up || s < 0 ? "no_data"
                   : configuring.load(std::memory_order_relaxed) ? "configuring"
                                                                  : to_string(static_cast<RmState>(s));
  const auto subs = subscribers.load(std::memory_order_relaxed);
  return fmt::format("{}, link {}, {} subscriber{}, {} imu messages", st, up ? "up" : "down", subs,
                     subs == 1 ? "" : "s", imu_messages.load(std::memory_order_relaxed));
}

}  // namespace rimu
