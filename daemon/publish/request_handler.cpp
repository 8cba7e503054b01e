#include "daemon/publish/request_handler.hpp"


#include "daemon/publish/reply_budget.hpp"

namespace rimu::publish {

RequestHandler::RequestHandler(const ReplyFormat& format, SubscriptionTable& table, AllowList allow,
                               double error_rate_per_s)
    : format_(format), table_(table), allow_(std::move(allow)), limiter_(error_rate_per_s) {}

void RequestHandler::reconfigure(AllowList allow, double error_rate_per_s) {
  allow_ = std::move(allow);
  limiter_ = ErrorLimiter(error_rate_per_s);
}

std::string RequestHandler::error_reply(const boost::asio::ip::udp::endpoint& from, const RequestError& e,
                                        std::size_t request_bytes, Clock::time_point now) {
  ++counters_.errors;
  // The size rule first: a reply that cannot be sent must not use up a token.
  std::string reply = first_fitting({format_.error(e.code, e.msg), format_.error(e.code, {})}, request_bytes);
  if (reply.empty() || !limiter_.allow(from.address(), now)) {
    ++counters_.errors_suppressed;
    return {};
  }
  return reply;
}

std::string RequestHandler::handle(const boost::asio::ip::udp::endpoint& from, std::string_view datagram,
                                   Clock::time_point now) {
  if (!allow_.allows(from.address())) {
    ++counters_.refused_sources;
    return {};
  }
  ++counters_.requests;
  const ParsedRequest parsed = parse_request(datagram);
  if (const auto* e = std::get_if<RequestError>(&parsed)) return error_reply(from, *e, datagram.size(), now);
  const Request& r = std::get<Request>(parsed);
  switch (r.cmd) {
    case Command::subscribe: {
      const auto lease = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.lease_s));
      const SubscribeResult res = table_.subscribe(from, r.streams, lease, now);
      if (res == SubscribeResult::full) {
        ++counters_.full;
        return error_reply(from, RequestError{error_code::full, "max subscribers reached"}, datagram.size(), now);
      }
      ++(res == SubscribeResult::added ? counters_.subscribes : counters_.renewals);
      return first_fitting({format_.ack(r, true), format_.ack(r, false)}, datagram.size());
    }
    case Command::unsubscribe:
      if (table_.unsubscribe(from)) ++counters_.unsubscribes;
      return first_fitting({format_.ack(r, false)}, datagram.size());
    case Command::status:
      return format_.status();  // exempt from the size rule (INTERFACES.md)
    case Command::version:
      return first_fitting({format_.version()}, datagram.size());
  }
  return {};
}

}  // namespace rimu::publish
