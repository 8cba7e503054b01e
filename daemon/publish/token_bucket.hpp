#pragma once
// A token bucket: at most `burst` at once, refilled at `rate` per second. Pure (the
// caller passes the time), a value type.
#include <chrono>

namespace rimu::publish {

class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;

  /// rate ≤ 0: nothing is ever allowed. burst < 1 is taken as 1. Starts full.
  TokenBucket(double rate_per_s, double burst);

  /// Takes one token if there is one at `now`.
  bool try_take(Clock::time_point now);

  double rate() const { return rate_; }

 private:
  double rate_;
  double burst_;
  double tokens_;
  Clock::time_point last_{};
  bool started_ = false;
};

}  // namespace rimu::publish
