#include "drivers/reed/modem_edge_detector.hpp"

namespace rimu::reed {

ModemEdgeDetector::ModemEdgeDetector(bool asserted, std::optional<std::uint32_t> count, bool invert)
    : asserted_(asserted), count_(count), invert_(invert) {}

std::optional<HostEdge> ModemEdgeDetector::on_wake(bool asserted, std::int64_t host_ns,
                                                   std::optional<std::uint32_t> count) {
  const bool changed = asserted != asserted_;
  // Transitions since the last wake-up, from the counter when there is one.
  std::uint32_t transitions = changed ? 1 : 0;
  if (count && count_) {
    transitions = *count - *count_;  // wraps correctly
  } else if (!changed) {
    transitions = 2;  // woken, yet the same level: it went and came back
  }
  if (count) count_ = count;
  if (!changed) {
    if (transitions == 0) {
      ++spurious_;
    } else {
      pending_lost_ += transitions;
      lost_total_ += transitions;
    }
    return std::nullopt;
  }
  asserted_ = asserted;
  // An odd number of transitions changed the level; all but the last were missed.
  const std::uint32_t missed = transitions > 0 ? transitions - 1 : 0;
  lost_total_ += missed;
  HostEdge edge;
  edge.host_ns = host_ns;
  edge.closed = asserted != invert_;
  edge.lost_before = pending_lost_ + missed;
  pending_lost_ = 0;
  return edge;
}

}  // namespace rimu::reed
