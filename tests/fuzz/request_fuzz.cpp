// libFuzzer target for the control socket's logic: datagrams into RequestHandler (the
// allow-list, parse_request, the subscription table, the error rate limit and the 4× reply
// rule), with the daemon's own reply formatting (JsonReplyFormat) and a real status message.
//
// Input layout: one or more datagrams separated by a 0xFF byte followed by one control byte
// (0xFF never occurs in UTF-8, so a plain request is a single datagram from source 0 at
// time 0). The control byte picks the source address (low 3 bits, below) and how far the
// clock moves before that datagram (high 5 bits × 50 ms), so leases expire and the rate
// limiter refills.
//
// Protocol 2: `"cookie":"*"` in a datagram is replaced by the sender's valid cookie of the
// moment (so the fuzzer reaches the proven paths); any other cookie is what it is.
//
// Invariants checked for every datagram (a violation aborts, which libFuzzer reports):
//  - never a crash, never an exception (handle and parse_request are noexcept in effect);
//  - a source outside the allow-list gets no reply at all and changes nothing;
//  - every reply is one JSON object with a string "type" and "v":1;
//  - no reply is larger than 4× its request, except `status`;
//  - the reply matches what parse_request makes of the datagram: an error carries the
//    parser's code and fixed message (never input echoed), status is the status message,
//    version has "proto":2, ack names the command; subscribe, unsubscribe and status
//    without a cookie key get at most a challenge (or, repeated by one source, an
//    "upgrade" error), with an invalid one at most a challenge, and change nothing; with a valid one subscribe leaves the sender in the
//    table with the streams and lease asked for, unless refused as full or host_full
//    (which only a new sender can be); unsubscribe leaves it out; over the host's request
//    budget nothing is replied and nothing changes but a renewal;
//  - the table never holds more than max_subscribers;
//  - error replies stay within the configured rate (burst + rate × elapsed), overall and
//    per source; the counters add up.
#include <boost/asio/ip/udp.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/rm/rm_status.hpp"
#include "daemon/message_format.hpp"
#include "daemon/publish/error_limiter.hpp"
#include "daemon/publish/request.hpp"
#include "daemon/publish/request_handler.hpp"
#include "daemon/publish/subscription_table.hpp"
#include "daemon/reply_format_json.hpp"

namespace {

using namespace rimu::publish;
using boost::asio::ip::make_address;
using boost::asio::ip::udp;
using nlohmann::json;
using Clock = RequestHandler::Clock;

[[noreturn]] void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "request_fuzz invariant violated: %s [%.*s]\n", what, static_cast<int>(detail.size()),
               detail.data());
  std::abort();
}

void check(bool ok, const char* what, std::string_view detail = {}) {
  if (!ok) fail(what, detail);
}

constexpr std::size_t max_subscribers = 3;
constexpr double error_rate = 20.0;
constexpr std::size_t max_datagrams = 32;

struct Source {
  const char* address;
  unsigned short port;
  bool allowed;  ///< under the default allow-list 127.0.0.0/8, ::1/128
};
// IPv4-mapped IPv6 sources are matched as the IPv4 address they carry (allow_list.hpp).
constexpr std::array<Source, 8> sources{{{"127.0.0.1", 40000, true},
                                         {"127.0.0.1", 40001, true},
                                         {"127.9.8.7", 5000, true},
                                         {"::1", 5000, true},
                                         {"::ffff:127.0.0.1", 6000, true},
                                         {"10.0.0.1", 5000, false},
                                         {"::2", 5000, false},
                                         {"::ffff:192.168.0.1", 7000, false}}};

const Subscriber* find(const SubscriptionTable& t, const udp::endpoint& ep) {
  for (const Subscriber& s : t.subscribers())
    if (s.endpoint == ep) return &s;
  return nullptr;
}

/// The status message of a daemon that has not seen data yet: a real, large `status`.
const std::string& status_text() {
  static const std::string text = rimu::status_message(rimu::StatusFacts{}).dump();
  return text;
}

const std::array<udp::endpoint, sources.size()>& source_endpoints() {
  static const auto endpoints = [] {
    std::array<udp::endpoint, sources.size()> e;
    for (std::size_t i = 0; i < sources.size(); ++i) e[i] = udp::endpoint(make_address(sources[i].address), sources[i].port);
    return e;
  }();
  return endpoints;
}

const AllowList& default_allow() {
  static const AllowList allow = *AllowList::parse({"127.0.0.0/8", "::1/128"});
  return allow;
}

struct Harness {
  rimu::JsonReplyFormat format{[] { return status_text(); }};
  SubscriptionTable table{max_subscribers};
  RequestHandler handler{format, table, default_allow(), error_rate};
  const std::array<udp::endpoint, sources.size()>& endpoints = source_endpoints();
  Clock::time_point start{std::chrono::seconds(1000)};
  Clock::time_point now = start;
  std::uint64_t datagrams = 0;
  std::uint64_t errors_sent = 0;
  std::array<std::uint64_t, sources.size()> errors_sent_to{};  ///< by address (sources 0 and 1 share one)
  std::uint64_t challenges_sent = 0;  ///< to unproven senders (their own budget)
  std::array<std::uint64_t, sources.size()> challenges_sent_to{};

  /// Error replies a token bucket of `rate` (burst = rate, at least 1) can give in the elapsed time.
  double bound(double rate) const {
    const double elapsed = std::chrono::duration<double>(now - start).count();
    return std::max(1.0, rate) * (1.0 + elapsed) + 1.0;
  }

  void send(std::uint8_t ctl, std::string_view raw) {
    const std::size_t si = ctl & 7u;
    const std::size_t ai = si == 1 ? 0 : si;  // the limiter keys on the address, not the port
    now += std::chrono::milliseconds(50) * (ctl >> 3);
    table.expire(now);  // as the daemon does before it handles a datagram
    const udp::endpoint& from = endpoints[si];
    std::string proven(raw);
    for (std::size_t at = proven.find(R"("cookie":"*")"); at != std::string::npos; at = proven.find(R"("cookie":"*")", at))
      proven.replace(at + 10, 1, handler.cookies().make(from, now));
    const std::string_view d = proven;
    const ControlCounters before = handler.counters();
    const Subscriber* had = find(table, from);
    const bool was_subscribed = had != nullptr;
    const Clock::time_point had_expires = had != nullptr ? had->expires : Clock::time_point{};
    const std::size_t size_before = table.size();
    ++datagrams;

    const std::string reply = handler.handle(from, d, now);
    const ControlCounters& after = handler.counters();
    check(table.size() <= max_subscribers, "more subscribers than the maximum");
    check(after.requests + after.refused_sources == datagrams, "requests and refusals do not add up");
    check(after.errors_suppressed <= after.errors, "more errors suppressed than made");

    if (!sources[si].allowed) {
      check(reply.empty(), "a source outside the allow-list got a reply", reply);
      check(after.refused_sources == before.refused_sources + 1, "refused source not counted");
      check(table.size() == size_before && (find(table, from) != nullptr) == was_subscribed,
            "a refused source changed the subscriptions");
      return;
    }
    check(after.requests == before.requests + 1, "allowed request not counted");
    if (after.refused_rate == before.refused_rate + 1) {
      check(reply.empty(), "a request over the host's budget got a reply", reply);
      check(table.size() == size_before && (find(table, from) != nullptr) == was_subscribed,
            "a request over the host's budget changed more than a renewal");
      return;
    }

    const ParsedRequest parsed = parse_request(d);
    json j;
    std::string type;
    if (!reply.empty()) {
      j = json::parse(reply, nullptr, false);
      check(!j.is_discarded(), "reply is not JSON", reply);
      check(j.is_object(), "reply is not an object", reply);
      check(j.contains("type") && j["type"].is_string(), "reply without a string type", reply);
      check(j.contains("v") && j["v"].is_number_integer() && j["v"].get<int>() == 1, "reply without v:1", reply);
      type = j["type"].get<std::string>();
      if (type != "status") check(reply.size() <= 4 * d.size(), "reply larger than 4x the request", reply);
    }

    if (const auto* e = std::get_if<RequestError>(&parsed)) {
      check(after.errors == before.errors + 1, "refused request not counted as an error");
      check(table.size() == size_before && (find(table, from) != nullptr) == was_subscribed,
            "a refused request changed the subscriptions");
      if (reply.empty()) {
        check(after.errors_suppressed == before.errors_suppressed + 1, "error without reply not counted");
        return;
      }
      check(type == "error", "a bad request got a reply other than error", reply);
      check(j.contains("code") && j["code"] == e->code, "error code differs from the parser's", reply);
      if (j.contains("msg")) check(j["msg"] == e->msg, "error msg is not the parser's fixed text", reply);
      ++errors_sent;
      ++errors_sent_to[ai];
    } else {
      const Request& r = std::get<Request>(parsed);
      const auto unchanged = [&] {
        return table.size() == size_before && (find(table, from) != nullptr) == was_subscribed &&
               (!was_subscribed || find(table, from)->expires == had_expires);
      };
      if (r.cmd != Command::version && !r.has_cookie) {
        // A challenge (first contact), or, for a source that keeps asking without a cookie,
        // an upgrade error: either way nothing changes and nothing but these is sent.
        const bool upgrade = after.refused_proto == before.refused_proto + 1;
        check(upgrade || after.refused_cookie == before.refused_cookie + 1, "a cookie-less request not counted");
        check(unchanged(), "a cookie-less request changed the subscriptions");
        check(reply.empty() || (upgrade ? type == "error" && j["code"] == "upgrade" : type == "challenge"),
              "a cookie-less request got neither a challenge nor an upgrade error", reply);
        if (!reply.empty() && upgrade) {
          ++errors_sent;
          ++errors_sent_to[ai];
        } else if (!reply.empty()) {
          ++challenges_sent;
          ++challenges_sent_to[ai];
        }
        return;
      }
      const CookieJar::Check proof =
          r.cmd == Command::version ? CookieJar::Check::current : handler.cookies().check(from, r.cookie, now);
      if (proof == CookieJar::Check::invalid) {
        check(after.refused_cookie == before.refused_cookie + 1, "request without a valid cookie not counted");
        check(unchanged(), "a request without a valid cookie changed the subscriptions");
        check(reply.empty() || type == "challenge", "no valid cookie, and the reply is no challenge", reply);
        if (!reply.empty()) {
          check(j.contains("cookie") && j["cookie"].is_string() &&
                    handler.cookies().check(from, j["cookie"].get<std::string>(), now) == CookieJar::Check::current,
                "the challenge's cookie is not the sender's current one", reply);
          ++challenges_sent;
          ++challenges_sent_to[ai];
        }
        return;
      }
      switch (r.cmd) {
        case Command::status:
          check(reply == status_text(), "status request did not get the status message", reply);
          break;
        case Command::version:
          if (!reply.empty())
            check(type == "version" && j["proto"] == 2 && j["version"].is_string(), "bad version reply", reply);
          break;
        case Command::unsubscribe:
          check(find(table, from) == nullptr, "still subscribed after unsubscribe");
          if (!reply.empty()) check(type == "ack" && j["cmd"] == "unsubscribe", "bad unsubscribe ack", reply);
          break;
        case Command::subscribe: {
          const bool full = after.full == before.full + 1;
          const bool host_full = after.host_full == before.host_full + 1;
          const bool refused = full || host_full;
          const Subscriber* s = find(table, from);
          if (refused) {
            check(!was_subscribed, "a renewal was refused");
            check(!full || size_before >= max_subscribers, "subscribe refused as full without cause");
            check(!host_full || table.count_host(from.address()) >= table.max_per_host(),
                  "subscribe refused as host_full without cause");
            check(s == nullptr, "refused subscriber is in the table");
            check(reply.empty() || (type == "error" && j["code"] == (full ? "full" : "host_full")),
                  "full without a full error", reply);
            if (!reply.empty()) {
              ++errors_sent;
              ++errors_sent_to[ai];
            }
          } else {
            check(after.full == before.full, "full counted for an accepted subscribe");
            check(s != nullptr, "subscriber missing after subscribe");
            check(s->streams == r.streams, "subscribed to other streams than asked");
            const auto lease = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.lease_s));
            check(s->expires == now + lease, "lease differs from the one asked");
            check(r.lease_s >= min_lease_s && r.lease_s <= max_lease_s, "accepted a lease outside 1-60 s");
            check(reply.empty() || (type == "ack" && j["cmd"] == "subscribe" && proof == CookieJar::Check::current) ||
                      (type == "challenge" && proof == CookieJar::Check::previous),
                  "bad subscribe ack (or new cookie)", reply);
            if (was_subscribed) check(after.renewals == before.renewals + 1, "renewal not counted");
            else check(after.subscribes == before.subscribes + 1, "new subscription not counted");
          }
          break;
        }
      }
    }
    check(static_cast<double>(errors_sent) <= bound(error_rate), "error replies above the global rate");
    check(static_cast<double>(errors_sent_to[ai]) <= bound(ErrorLimiter::per_source_rate(error_rate)),
          "error replies above the per-source rate");
    check(static_cast<double>(challenges_sent) <= bound(error_rate), "challenges above the global rate");
    check(static_cast<double>(challenges_sent_to[ai]) <= bound(ErrorLimiter::per_source_rate(error_rate)),
          "challenges above the per-source rate");
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Harness h;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::uint8_t ctl = 0;
  std::size_t pos = 0;
  for (std::size_t n = 0; n < max_datagrams; ++n) {
    const std::size_t sep = in.find('\xff', pos);
    const std::string_view d = in.substr(pos, sep == std::string_view::npos ? in.npos : sep - pos);
    h.send(ctl, d);
    if (sep == std::string_view::npos || sep + 1 >= in.size()) break;
    ctl = static_cast<std::uint8_t>(in[sep + 1]);
    pos = sep + 2;
  }
  return 0;
}
