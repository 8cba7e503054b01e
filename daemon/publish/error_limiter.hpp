#pragma once
// Rate limit of `error` replies (publish.error_rate_per_s): one bucket for all sources
// and one per source address (a quarter of the global rate, at least 1/s), so one noisy
// client cannot use up the replies of the others. Pure; the per-source table has a fixed
// size and forgets the least recently seen source when full.
#include <boost/asio/ip/address.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

#include "daemon/publish/token_bucket.hpp"

namespace rimu::publish {

class ErrorLimiter {
 public:
  using Clock = TokenBucket::Clock;
  static constexpr std::size_t max_sources = 64;

  explicit ErrorLimiter(double rate_per_s);

  /// True when an error reply to `source` may be sent at `now` (takes the tokens).
  bool allow(const boost::asio::ip::address& source, Clock::time_point now);

  /// Per-source rate for a global rate.
  static double per_source_rate(double rate_per_s);

  std::uint64_t suppressed() const { return suppressed_; }

 private:
  struct Entry {
    boost::asio::ip::address address;
    TokenBucket bucket{0, 1};
    Clock::time_point last_seen{};
    bool used = false;
  };
  Entry& entry_for(const boost::asio::ip::address& source, Clock::time_point now);

  double rate_;
  TokenBucket global_;
  std::array<Entry, max_sources> sources_{};
  std::uint64_t suppressed_ = 0;
};

}  // namespace rimu::publish
