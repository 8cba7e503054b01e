#include "daemon/publish/error_limiter.hpp"

#include <algorithm>

namespace rimu::publish {

double ErrorLimiter::per_source_rate(double rate_per_s) {
  if (rate_per_s <= 0.0) return 0.0;
  return std::max(1.0, rate_per_s / 4.0);
}

ErrorLimiter::ErrorLimiter(double rate_per_s) : rate_(rate_per_s), global_(rate_per_s, rate_per_s) {}

ErrorLimiter::Entry& ErrorLimiter::entry_for(const boost::asio::ip::address& source, Clock::time_point now) {
  Entry* oldest = &sources_[0];
  for (Entry& e : sources_) {
    if (e.used && e.address == source) return e;
    if (!e.used) {
      oldest = &e;
      break;
    }
    if (e.last_seen < oldest->last_seen) oldest = &e;
  }
  const double r = per_source_rate(rate_);
  *oldest = Entry{source, TokenBucket(r, r), now, true};
  return *oldest;
}

bool ErrorLimiter::allow(const boost::asio::ip::address& source, Clock::time_point now) {
  Entry& e = entry_for(source, now);
  e.last_seen = now;
  // The source's own bucket first: a flooding source must not drain the global one.
  if (!e.bucket.try_take(now) || !global_.try_take(now)) {
    ++suppressed_;
    return false;
  }
  return true;
}

}  // namespace rimu::publish
