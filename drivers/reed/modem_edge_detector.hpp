#pragma once
// The logic of the modem-line reed source, apart from any ioctl: from the level read
// after each wake-up (and the kernel's transition counter, when the driver keeps one)
// to edges with the count of edges missed in between.
#include "drivers/reed/host_edge.hpp"

#include <cstdint>
#include <optional>

namespace rimu::reed {

/// Turns wake-ups into edges. Pure.
class ModemEdgeDetector {
 public:
  /// `asserted`: the line's level at start; `count`: the driver's transition counter at
  /// start (nullopt when the driver has none); `invert`: closed = not asserted.
  ModemEdgeDetector(bool asserted, std::optional<std::uint32_t> count, bool invert);

  /// One wake-up: the level read after it, its host time and the counter. Returns the
  /// edge when the level changed. Transitions that the level does not show (it went and
  /// came back before it was read) are carried into the next edge's lost_before; without
  /// a counter, an unchanged level after a wake-up counts as two missed transitions.
  std::optional<HostEdge> on_wake(bool asserted, std::int64_t host_ns, std::optional<std::uint32_t> count);

  /// Wake-ups that showed no change and no counted transition.
  std::uint64_t spurious() const { return spurious_; }
  /// Edges known to be missed so far.
  std::uint64_t lost() const { return lost_total_; }
  bool asserted() const { return asserted_; }

 private:
  bool asserted_;
  std::optional<std::uint32_t> count_;
  bool invert_;
  std::uint32_t pending_lost_ = 0;
  std::uint64_t spurious_ = 0;
  std::uint64_t lost_total_ = 0;
};

}  // namespace rimu::reed
