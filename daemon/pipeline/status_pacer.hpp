#pragma once
// When the next `status` is due on a clock that only goes forward between restarts: the
// device time of the samples (`rimud --replay`, as fast as the file reads). Live, the I/O
// thread's timer is the clock (DeviceLink), and this stays off.
#include <cmath>

namespace rimu::pipeline {

class StatusPacer {
 public:
  /// `period_s` ≤ 0: never due.
  explicit StatusPacer(double period_s = 0.0) : period_(period_s) {}

  /// True when a status is due at `t` (the next one is then a period on). Time that went
  /// back by more than a period (a device restart) paces afresh: else no status would come
  /// until the new run caught up with the old one's time.
  bool due(double t) {
    if (period_ <= 0.0) return false;
    if (!std::isfinite(next_) || t < next_ - period_) next_ = t + period_;
    if (t < next_) return false;
    next_ += period_ * std::floor((t - next_) / period_ + 1.0);
    return true;
  }

 private:
  double period_;
  double next_ = NAN;
};

}  // namespace rimu::pipeline
