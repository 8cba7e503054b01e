#include "drivers/reed/host_edge.hpp"

namespace rimu::reed {

std::optional<ReedEdge> to_reed_edge(const HostEdge& edge, const clock::DeviceClockModel& model) {
  if (!model.ready()) {
    return std::nullopt;
  }
  ReedEdge out;
  out.t_ns = model.to_device(static_cast<double>(edge.host_ns) * 1e-9);
  out.closed = edge.closed;
  out.lost_before = edge.lost_before;
  return out;
}

}  // namespace rimu::reed
