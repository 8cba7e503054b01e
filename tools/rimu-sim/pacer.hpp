#pragma once
// Real-time pacing of the simulated stream: stream time → absolute CLOCK_MONOTONIC
// deadlines, so waiting never accumulates drift.
#include <time.h>

namespace rimu::sim {

/// Maps stream seconds to monotonic wall seconds at `speed` × real time.
class Pacer {
 public:
  explicit Pacer(double speed = 1.0) : speed_(speed) {}

  /// Monotonic seconds now.
  static double now() {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

  /// Stream time 0 is now.
  void start() { origin_ = now(); }

  /// The absolute wall time [s] at which stream time `t` is due.
  double due(double t) const { return origin_ + t / speed_; }

  /// A relative timeout until the absolute wall time `wall` (0 when past).
  static timespec until(double wall) {
    double d = wall - now();
    if (d < 0.0) d = 0.0;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(d);
    ts.tv_nsec = static_cast<long>((d - static_cast<double>(ts.tv_sec)) * 1e9);
    return ts;
  }

  double speed() const { return speed_; }

 private:
  double speed_;
  double origin_ = 0.0;
};

}  // namespace rimu::sim
