// The control logic without the socket: allow-list first, then the host's request budget,
// the request, protocol 2's cookie; the reply size rule (≤ 4× the request, except status,
// which needs a cookie), the error rate limit, subscriptions and the per-host lease limit.
// Time is injected: cookie expiry is tested without waiting.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/publish/reply_budget.hpp"
#include "daemon/publish/request_handler.hpp"
#include "daemon/reply_format_json.hpp"

namespace rimu::publish {
namespace {

using namespace std::chrono_literals;
using boost::asio::ip::make_address;
using boost::asio::ip::udp;
using Clock = RequestHandler::Clock;

/// The start of a cookie slot, far from the steady clock's epoch.
constexpr Clock::time_point slot_start{CookieJar::slot_length * 1000};

struct Fixture {
  std::string status_text = std::string(900, 's');
  JsonReplyFormat format{[this] { return status_text; }};
  SubscriptionTable table{8};
  RequestHandler handler{format, table, *AllowList::parse({"127.0.0.0/8", "fd00::/8"}), 1000, 1000};
  Clock::time_point now = slot_start;
  udp::endpoint from{make_address("127.0.0.1"), 5000};

  std::string send(std::string_view req) { return handler.handle(from, req, now); }
  nlohmann::json send_json(std::string_view req) {
    const std::string r = send(req);
    return r.empty() ? nlohmann::json() : nlohmann::json::parse(r);
  }
  /// `req` (a JSON object text) with this source's valid cookie of now.
  std::string proven(std::string_view req) const {
    nlohmann::json j = nlohmann::json::parse(req);
    j["cookie"] = handler.cookies().make(from, now);
    return j.dump();
  }
  nlohmann::json send_proven(std::string_view req) { return send_json(proven(req)); }
  std::optional<Clock::time_point> expiry_of(const udp::endpoint& e) const {
    for (const Subscriber& s : table.subscribers())
      if (s.endpoint == e) return s.expires;
    return std::nullopt;
  }
};

TEST(ReplyBudget, FourTimesTheRequest) {
  EXPECT_TRUE(reply_fits(40, 10));
  EXPECT_FALSE(reply_fits(41, 10));
  EXPECT_FALSE(reply_fits(1, 0));
  EXPECT_EQ(first_fitting({std::string(50, 'a'), std::string(30, 'b')}, 10), std::string(30, 'b'));
  EXPECT_EQ(first_fitting({std::string(50, 'a')}, 10), "");
}

TEST(RequestHandler, RepliesToEachCommand) {
  Fixture f;
  const nlohmann::json ack = f.send_proven(R"({"cmd":"subscribe","streams":["imu"],"lease_s":5})");
  EXPECT_EQ(ack["type"], "ack");
  EXPECT_EQ(ack["cmd"], "subscribe");
  EXPECT_EQ(ack["lease_s"], 5.0);
  EXPECT_EQ(ack["streams"], nlohmann::json::array({"imu"}));
  EXPECT_EQ(f.table.size(), 1u);
  EXPECT_EQ(f.send_json(R"({"cmd":"version"})")["type"], "version");  // version needs no cookie
  EXPECT_EQ(f.send(f.proven(R"({"cmd":"status"})")), f.status_text);  // status is exempt from the size rule
  EXPECT_EQ(f.send_proven(R"({"cmd":"unsubscribe"})")["cmd"], "unsubscribe");
  EXPECT_EQ(f.table.size(), 0u);
  EXPECT_EQ(f.send_proven(R"({"cmd":"unsubscribe"})")["type"], "ack");  // idempotent
  EXPECT_EQ(f.handler.counters().subscribes, 1u);
  EXPECT_EQ(f.handler.counters().unsubscribes, 1u);
}

TEST(RequestHandler, FirstContactGetsOnlyAChallengeNoBiggerThanFourTimesTheRequest) {
  Fixture f;
  const std::string req = R"({"cmd":"subscribe","streams":["imu"],"cookie":""})";
  const std::string reply = f.send(req);
  EXPECT_EQ(f.table.size(), 0u) << "no stream before the proof";
  const nlohmann::json c = nlohmann::json::parse(reply);
  EXPECT_EQ(c["type"], "challenge");
  EXPECT_EQ(c["v"], 1);
  const std::string cookie = c["cookie"];
  EXPECT_EQ(cookie.size(), 32u);
  EXPECT_EQ(reply, R"({"type":"challenge","v":1,"cookie":")" + cookie + "\"}");
  EXPECT_LE(reply.size(), 4 * req.size());
  // The smallest protocol-2 request still fits the challenge.
  const std::string smallest = R"({"cmd":"status","cookie":""})";
  EXPECT_LE(f.send(smallest).size(), 4 * smallest.size());
  EXPECT_FALSE(f.send(smallest).empty());
  // The same request with the cookie starts the stream.
  nlohmann::json again = nlohmann::json::parse(req);
  again["cookie"] = cookie;
  EXPECT_EQ(f.send_json(again.dump())["type"], "ack");
  EXPECT_EQ(f.table.size(), 1u);
  EXPECT_EQ(f.handler.counters().challenges, 3u);
  EXPECT_EQ(f.handler.counters().refused_cookie, 3u);
}

TEST(RequestHandler, AForgedOrForeignCookieGetsAChallenge) {
  Fixture f;
  const std::string mine = f.handler.cookies().make(f.from, f.now);
  const auto with = [](const std::string& cookie) {
    return R"({"cmd":"subscribe","cookie":")" + cookie + "\"}";
  };
  for (const std::string& bad : {std::string(32, '0'), std::string("abc"), mine.substr(0, 31) + "x", mine + "00"}) {
    EXPECT_EQ(f.send_json(with(bad))["type"], "challenge") << bad;
  }
  // Bound to the port and the address.
  f.from = udp::endpoint(make_address("127.0.0.1"), 5001);
  EXPECT_EQ(f.send_json(with(mine))["type"], "challenge");
  f.from = udp::endpoint(make_address("127.0.0.2"), 5000);
  EXPECT_EQ(f.send_json(with(mine))["type"], "challenge");
  EXPECT_EQ(f.table.size(), 0u);
  // Another rimud (another key) made it: not valid here.
  const CookieJar other;
  f.from = udp::endpoint(make_address("127.0.0.1"), 5000);
  EXPECT_EQ(f.send_json(with(other.make(f.from, f.now)))["type"], "challenge");
  EXPECT_EQ(f.send_json(with(mine))["type"], "ack");
}

TEST(RequestHandler, ACookielessRequestIsChallengedAndOneThatKeepsComingIsToldToUpgrade) {
  Fixture f;
  // First contact as INTERFACES.md has it: no cookie, a challenge (a protocol-2 client
  // answers it; so may one that sends "cookie":"").
  const std::string p1 = R"({"cmd":"subscribe","streams":["imu","status","event"],"lease_s":10})";
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
  // The third cookie-less request of the same source within 30 s: a protocol-1 client,
  // which never answers; told what to upgrade, from then on.
  const nlohmann::json e = f.send_json(p1);
  EXPECT_EQ(e["type"], "error");
  EXPECT_EQ(e["code"], "upgrade");
  EXPECT_NE(e["msg"].get<std::string>().find("protocol 2"), std::string::npos) << e;
  EXPECT_EQ(f.send_json(R"({"cmd":"subscribe"})")["code"], "upgrade");  // shorter msg, still fits
  EXPECT_EQ(f.send_json(R"({"cmd":"status"})")["code"], "upgrade");     // the code only
  EXPECT_EQ(f.send_json(R"({"cmd":"unsubscribe"})")["code"], "upgrade");
  EXPECT_EQ(f.table.size(), 0u);
  EXPECT_EQ(f.handler.counters().refused_proto, 4u);
  // Another port of the same host is another client: challenged.
  f.from = udp::endpoint(f.from.address(), static_cast<unsigned short>(f.from.port() + 1));
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
  // A source that answers a challenge starts over; after 30 s of quiet too.
  const nlohmann::json c = f.send_json(p1);
  ASSERT_EQ(c["type"], "challenge");
  nlohmann::json with = nlohmann::json::parse(p1);
  with["cookie"] = c["cookie"];
  EXPECT_EQ(f.send_json(with.dump())["type"], "ack");
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
  f.now += std::chrono::seconds(31);
  EXPECT_EQ(f.send_json(p1)["type"], "challenge");
}

TEST(RequestHandler, NoReplyExceedsFourTimesTheRequest) {
  Fixture f;
  for (std::string req : {std::string("x"), std::string("{}"), std::string("[1,2]"), std::string("123456789"),
                          std::string("0123456789"), std::string(R"({"cmd":"x"})"), std::string(R"({"cmd":"subscribe"})"),
                          std::string(R"({"cmd":"version"})"), std::string(R"({"cmd":"unsubscribe"})"),
                          std::string(R"({"cmd":"status"})"), std::string(R"({"cmd":"status","cookie":""})"),
                          std::string(R"({"cmd":"subscribe","cookie":"0"})"), std::string(2000, '{')}) {
    const std::string reply = f.send(req);
    EXPECT_TRUE(reply_fits(reply.size(), std::min<std::size_t>(req.size(), max_request_bytes + 1)))
        << req.substr(0, 20) << " → " << reply;
  }
  // 10 bytes allow the code without msg (40 bytes); 9 bytes allow nothing.
  const nlohmann::json ten = f.send_json("0123456789");
  EXPECT_EQ(ten["code"], "bad_json");
  EXPECT_FALSE(ten.contains("msg"));
  EXPECT_EQ(f.send("123456789"), "");
  const nlohmann::json longer = f.send_json("this is quite obviously not json");
  EXPECT_EQ(longer["code"], "bad_json");
  EXPECT_TRUE(longer.contains("msg"));
  // subscribe's short form still acks (the detailed ack would be too big).
  const nlohmann::json ack = f.send_proven(R"({"cmd":"subscribe"})");
  EXPECT_EQ(ack["type"], "ack");
}

TEST(RequestHandler, CookieOfThePreviousSlotRenewsAndHandsOutANewOneThenExpires) {
  Fixture f;
  const std::string old = f.handler.cookies().make(f.from, f.now);
  const std::string req = R"({"cmd":"subscribe","lease_s":10,"cookie":")" + old + "\"}";
  EXPECT_EQ(f.send_json(req)["type"], "ack");
  f.now += 29s;  // same slot
  EXPECT_EQ(f.send_json(req)["type"], "ack");
  f.now += 2s;   // the next slot: still valid, renewed, and a fresh cookie instead of the ack
  const nlohmann::json c = f.send_json(req);
  EXPECT_EQ(c["type"], "challenge");
  EXPECT_NE(c["cookie"], old);
  EXPECT_EQ(f.expiry_of(f.from), f.now + 10s) << "the renewal with the aging cookie counts";
  EXPECT_EQ(f.handler.cookies().check(f.from, c["cookie"].get<std::string>(), f.now), CookieJar::Check::current);
  f.now += 30s;  // two slots on: expired, a new challenge, the lease not renewed
  const auto before = f.expiry_of(f.from);
  EXPECT_EQ(f.send_json(req)["type"], "challenge");
  EXPECT_EQ(f.expiry_of(f.from), before);
  // Status and unsubscribe with the expired cookie: challenged too, nothing changes.
  EXPECT_EQ(f.send_json(R"({"cmd":"status","cookie":")" + old + "\"}")["type"], "challenge");
  EXPECT_EQ(f.send_json(R"({"cmd":"unsubscribe","cookie":")" + old + "\"}")["type"], "challenge");
  EXPECT_EQ(f.table.size(), 1u);
}

TEST(RequestHandler, AClientRenewingEveryFewSecondsNeverLosesItsStream) {
  Fixture f;
  f.now += 17s;  // not at a slot boundary
  std::string cookie;
  std::size_t challenges = 0;
  const auto subscribe = [&] {
    for (int tries = 0; tries < 3; ++tries) {  // a challenge is answered at once
      const nlohmann::json r = f.send_json(R"({"cmd":"subscribe","lease_s":10,"cookie":")" + cookie + "\"}");
      if (r["type"] != "challenge") return r;
      ++challenges;
      cookie = r["cookie"];
    }
    return nlohmann::json();
  };
  ASSERT_EQ(subscribe()["type"], "ack");
  for (int step = 0; step < 100; ++step) {  // 5 minutes, renewing every 3 s
    f.now += 3s;
    f.table.expire(f.now);
    ASSERT_TRUE(f.expiry_of(f.from)) << "lost the stream at " << step * 3 << " s";
    ASSERT_EQ(subscribe()["type"], "ack") << step;
  }
  EXPECT_EQ(challenges, 1u + 10u) << "the first contact and one new cookie per 30 s slot";
}

TEST(RequestHandler, AForgedUnsubscribeOrStatusGetsNothingButAChallenge) {
  Fixture f;
  ASSERT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack");
  EXPECT_EQ(f.send_json(R"({"cmd":"unsubscribe","cookie":""})")["type"], "challenge");
  EXPECT_EQ(f.send_json(R"({"cmd":"status","cookie":""})")["type"], "challenge");
  EXPECT_EQ(f.table.size(), 1u);
}

TEST(RequestHandler, SourcesOutsideTheAllowListGetNothing) {
  Fixture f;
  f.from = udp::endpoint(make_address("192.168.0.9"), 5000);
  EXPECT_EQ(f.send(f.proven(R"({"cmd":"status"})")), "");
  EXPECT_EQ(f.send("garbage garbage garbage"), "");
  EXPECT_EQ(f.send(f.proven(R"({"cmd":"subscribe"})")), "");
  EXPECT_EQ(f.table.size(), 0u);
  EXPECT_EQ(f.handler.counters().refused_sources, 3u);
  EXPECT_EQ(f.handler.counters().requests, 0u);
}

TEST(RequestHandler, FullTableGivesFull) {
  Fixture f;
  f.table.set_max(2);
  f.send_proven(R"({"cmd":"subscribe"})");
  f.from = udp::endpoint(make_address("127.0.0.1"), 5001);
  f.send_proven(R"({"cmd":"subscribe"})");
  f.from = udp::endpoint(make_address("127.0.0.1"), 5002);
  const nlohmann::json e = f.send_proven(R"({"cmd":"subscribe","streams":["imu"]})");
  EXPECT_EQ(e["code"], "full");
  EXPECT_EQ(f.handler.counters().full, 1u);
}

TEST(RequestHandler, AtMostMaxLeasesPerHost) {
  Fixture f;  // table: 8 subscribers, 4 per host (the default)
  for (unsigned short port = 6000; port < 6004; ++port) {
    f.from = udp::endpoint(make_address("127.0.0.7"), port);
    EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack") << port;
  }
  f.from = udp::endpoint(make_address("127.0.0.7"), 6004);
  const nlohmann::json e = f.send_proven(R"({"cmd":"subscribe"})");
  EXPECT_EQ(e["code"], "host_full");
  EXPECT_EQ(f.handler.counters().host_full, 1u);
  f.from = udp::endpoint(make_address("127.0.0.7"), 6001);
  EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack") << "a renewal is not a new lease";
  f.from = udp::endpoint(make_address("127.0.0.8"), 6004);
  EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack") << "another host has its own leases";
  // IPv6 counts by the /64: two addresses of one /64 are one host.
  f.table.set_max_per_host(1);
  f.from = udp::endpoint(make_address("fd00:1:2:3::1"), 7000);
  EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack");
  f.from = udp::endpoint(make_address("fd00:1:2:3::2"), 7000);
  EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["code"], "host_full");
  f.from = udp::endpoint(make_address("fd00:1:2:4::2"), 7000);
  EXPECT_EQ(f.send_proven(R"({"cmd":"subscribe"})")["type"], "ack");
}

TEST(RequestHandler, EachHostHasItsOwnRequestBudget) {
  Fixture f;
  f.handler.reconfigure(*AllowList::parse({"127.0.0.0/8"}), 1000, 5);  // 5 a second, burst 5
  f.from = udp::endpoint(make_address("127.0.0.3"), 5000);
  int replies = 0;
  for (int i = 0; i < 50; ++i) {
    f.from.port(static_cast<unsigned short>(5000 + i));  // one host, many ports
    replies += f.send(R"({"cmd":"version"})").empty() ? 0 : 1;
  }
  EXPECT_EQ(replies, 5);
  EXPECT_EQ(f.handler.counters().refused_rate, 45u);
  // Another host is not affected.
  f.from = udp::endpoint(make_address("127.0.0.4"), 5000);
  EXPECT_FALSE(f.send(R"({"cmd":"version"})").empty());
  // The bucket refills.
  f.from = udp::endpoint(make_address("127.0.0.3"), 5000);
  f.now += 1s;
  replies = 0;
  for (int i = 0; i < 50; ++i) replies += f.send(R"({"cmd":"version"})").empty() ? 0 : 1;
  EXPECT_EQ(replies, 5);
}

TEST(RequestHandler, OverTheBudgetAValidRenewalStillRenewsSilently) {
  Fixture f;
  f.handler.reconfigure(*AllowList::parse({"127.0.0.0/8"}), 1000, 2);
  const udp::endpoint honest(make_address("127.0.0.9"), 5000);
  f.from = honest;
  ASSERT_EQ(f.send_proven(R"({"cmd":"subscribe","lease_s":10})")["type"], "ack");
  const std::string renewal = f.proven(R"({"cmd":"subscribe","lease_s":10})");
  // A flood claiming the honest host (other ports, and its own address and port with
  // forged cookies and unsubscribes) uses up the host's budget ...
  f.now += 5s;
  for (int i = 0; i < 100; ++i) {
    f.from = udp::endpoint(make_address("127.0.0.9"), static_cast<unsigned short>(6000 + i));
    f.send(R"({"cmd":"subscribe","cookie":""})");
    f.from = honest;
    f.send(R"({"cmd":"unsubscribe","cookie":"00000000000000000000000000000000"})");
  }
  EXPECT_EQ(f.table.size(), 1u);
  // ... but the honest renewal still extends the lease (no reply: over the budget).
  f.from = honest;
  EXPECT_EQ(f.send(renewal), "");
  EXPECT_EQ(f.expiry_of(honest), f.now + 10s);
  EXPECT_GE(f.handler.counters().refused_rate, 199u);
}

TEST(RequestHandler, AFloodFromForgedSourcesGetsFewRepliesAndNoStreams) {
  Fixture f;
  f.handler.reconfigure(*AllowList::parse({"127.0.0.0/8"}), 20, 20);
  std::size_t replies = 0, bytes = 0, sent = 0;
  std::uint32_t x = 12345;
  for (int i = 0; i < 20000; ++i) {  // 20 000 datagrams in 1 s, each from a new address
    x = x * 1664525u + 1013904223u;
    f.from = udp::endpoint(boost::asio::ip::address_v4(0x7f000000u | (x >> 8)), static_cast<unsigned short>(x & 0xffff));
    f.now = slot_start + std::chrono::microseconds(50 * i);
    const std::string req = R"({"cmd":"subscribe","streams":["imu"],"lease_s":60,"cookie":""})";
    sent += req.size();
    const std::string r = f.send(req);
    replies += r.empty() ? 0 : 1;
    bytes += r.size();
  }
  EXPECT_EQ(f.table.size(), 0u) << "no stream without proof";
  EXPECT_LE(replies, 20u + 20u) << "the global challenge budget: burst + 1 s at the rate";
  EXPECT_LE(bytes * 100, sent) << "replies are under 1 % of what the flood sent";
}

TEST(RequestHandler, ErrorsAreRateLimited) {
  Fixture f;
  f.handler.reconfigure(*AllowList::parse({"127.0.0.0/8"}), 4, 1000);  // per source 1/s
  int replies = 0;
  for (int i = 0; i < 50; ++i) replies += f.send(R"({"cmd":"nope!"})").empty() ? 0 : 1;
  EXPECT_EQ(replies, 1);
  f.now += 1s;
  EXPECT_FALSE(f.send(R"({"cmd":"nope!"})").empty());
  // Good requests are not limited by it.
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(f.send(R"({"cmd":"version"})").empty());
  EXPECT_EQ(f.handler.counters().errors_suppressed, 49u);
}

TEST(RequestHandler, ReconfigureChangesTheAllowListAndKeepsTheCookies) {
  Fixture f;
  const std::string req = f.proven(R"({"cmd":"subscribe"})");
  f.handler.reconfigure(*AllowList::parse({"10.0.0.0/8"}), 20);
  EXPECT_EQ(f.send(R"({"cmd":"version"})"), "");
  f.handler.reconfigure(*AllowList::parse({"127.0.0.1"}), 20);
  EXPECT_NE(f.send(R"({"cmd":"version"})"), "");
  EXPECT_EQ(f.send_json(req)["type"], "ack");
}

}  // namespace
}  // namespace rimu::publish
