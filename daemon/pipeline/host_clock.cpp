#include "daemon/pipeline/host_clock.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

namespace rimu::pipeline {

namespace {

double clock_s(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace

ArrivalTime ArrivalTime::now() { return {clock_s(CLOCK_MONOTONIC), clock_s(CLOCK_REALTIME)}; }

HostClock::HostClock(bool enabled, const clock::DeviceClockOptions& options) : enabled_(enabled), model_(options) {}

std::optional<ReedEdge> HostClock::to_device(const reed::HostEdge& edge) const {
  if (!enabled_) return std::nullopt;
  return reed::to_reed_edge(edge, model_);
}

double HostClock::since_sample_s(double now_mono_s) const {
  return last_sample_mono_s_ < 0 ? -1.0 : std::max(0.0, now_mono_s - last_sample_mono_s_);
}

}  // namespace rimu::pipeline
