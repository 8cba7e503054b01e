#include "daemon/publish/subscription_table.hpp"

#include <algorithm>

namespace rimu::publish {

SubscriptionTable::SubscriptionTable(std::size_t max_subscribers) : max_(max_subscribers) {
  subs_.reserve(64);
}

SubscribeResult SubscriptionTable::subscribe(const boost::asio::ip::udp::endpoint& from, StreamSet streams,
                                             Clock::duration lease, Clock::time_point now) {
  for (Subscriber& s : subs_) {
    if (s.endpoint == from) {
      s.streams = streams;
      s.expires = now + lease;
      return SubscribeResult::renewed;
    }
  }
  if (subs_.size() >= max_) return SubscribeResult::full;
  subs_.push_back(Subscriber{from, streams, now + lease});
  return SubscribeResult::added;
}

bool SubscriptionTable::unsubscribe(const boost::asio::ip::udp::endpoint& from) {
  const auto it = std::find_if(subs_.begin(), subs_.end(), [&](const Subscriber& s) { return s.endpoint == from; });
  if (it == subs_.end()) return false;
  subs_.erase(it);
  return true;
}

std::size_t SubscriptionTable::expire(Clock::time_point now) {
  const auto before = subs_.size();
  std::erase_if(subs_, [&](const Subscriber& s) { return s.expires <= now; });
  return before - subs_.size();
}

std::optional<SubscriptionTable::Clock::time_point> SubscriptionTable::next_expiry() const {
  std::optional<Clock::time_point> t;
  for (const Subscriber& s : subs_)
    if (!t || s.expires < *t) t = s.expires;
  return t;
}

}  // namespace rimu::publish
