#include "daemon/publish/token_bucket.hpp"

#include <algorithm>

namespace rimu::publish {

TokenBucket::TokenBucket(double rate_per_s, double burst)
    : rate_(rate_per_s), burst_(std::max(1.0, burst)), tokens_(burst_) {}

bool TokenBucket::try_take(Clock::time_point now) {
  if (rate_ <= 0.0) return false;
  if (started_ && now > last_) {
    const double dt = std::chrono::duration<double>(now - last_).count();
    tokens_ = std::min(burst_, tokens_ + dt * rate_);
  }
  if (!started_ || now > last_) last_ = now;
  started_ = true;
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace rimu::publish
