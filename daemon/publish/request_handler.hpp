#pragma once
// The control socket's logic without the socket: a datagram from an address in, the reply
// (or nothing) out, the subscription table updated. Pure: the caller passes the time.
//
// Order of checks: the allow-list (outside: nothing at all, not even an error), then the
// request; error replies pass the rate limit (global and per source) and every reply the
// 4× size rule (except status).
#include <boost/asio/ip/udp.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "daemon/publish/allow_list.hpp"
#include "daemon/publish/error_limiter.hpp"
#include "daemon/publish/reply_format.hpp"
#include "daemon/publish/request.hpp"
#include "daemon/publish/subscription_table.hpp"

namespace rimu::publish {

/// What the handler has done (for `status` and the logs).
struct ControlCounters {
  std::uint64_t requests = 0;           ///< datagrams from allowed sources
  std::uint64_t refused_sources = 0;    ///< datagrams from sources outside the allow-list
  std::uint64_t errors = 0;             ///< requests that were refused
  std::uint64_t errors_suppressed = 0;  ///< of which no error reply went out (rate or size)
  std::uint64_t subscribes = 0;         ///< new subscriptions
  std::uint64_t renewals = 0;
  std::uint64_t unsubscribes = 0;
  std::uint64_t full = 0;               ///< subscriptions refused for max_subscribers
};

class RequestHandler {
 public:
  using Clock = std::chrono::steady_clock;

  RequestHandler(const ReplyFormat& format, SubscriptionTable& table, AllowList allow, double error_rate_per_s);

  /// Handles one datagram; returns the reply to send to `from` ("" for none).
  std::string handle(const boost::asio::ip::udp::endpoint& from, std::string_view datagram, Clock::time_point now);

  /// Live reconfiguration (SIGHUP): a new allow-list and error rate (the rate limiter starts over).
  void reconfigure(AllowList allow, double error_rate_per_s);

  const ControlCounters& counters() const { return counters_; }

 private:
  std::string error_reply(const boost::asio::ip::udp::endpoint& from, const RequestError& e,
                          std::size_t request_bytes, Clock::time_point now);

  const ReplyFormat& format_;
  SubscriptionTable& table_;
  AllowList allow_;
  ErrorLimiter limiter_;
  ControlCounters counters_;
};

}  // namespace rimu::publish
