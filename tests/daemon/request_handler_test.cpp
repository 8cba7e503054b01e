// The control logic without the socket: allow-list first, then the request; the reply
// size rule (≤ 4× the request, except status), the error rate limit, subscriptions.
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

struct Fixture {
  std::string status_text = std::string(900, 's');
  JsonReplyFormat format{[this] { return status_text; }};
  SubscriptionTable table{2};
  RequestHandler handler{format, table, AllowList::parse({"127.0.0.0/8"}), 1000};
  Clock::time_point now{};
  udp::endpoint from{make_address("127.0.0.1"), 5000};

  std::string send(std::string_view req) { return handler.handle(from, req, now); }
  nlohmann::json send_json(std::string_view req) {
    const std::string r = send(req);
    return r.empty() ? nlohmann::json() : nlohmann::json::parse(r);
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
  const nlohmann::json ack = f.send_json(R"({"cmd":"subscribe","streams":["imu"],"lease_s":5})");
  EXPECT_EQ(ack["type"], "ack");
  EXPECT_EQ(ack["cmd"], "subscribe");
  EXPECT_EQ(ack["lease_s"], 5.0);
  EXPECT_EQ(ack["streams"], nlohmann::json::array({"imu"}));
  EXPECT_EQ(f.table.size(), 1u);
  EXPECT_EQ(f.send_json(R"({"cmd":"version"})")["type"], "version");
  EXPECT_EQ(f.send(R"({"cmd":"status"})"), f.status_text);  // status is exempt from the size rule
  EXPECT_EQ(f.send_json(R"({"cmd":"unsubscribe"})")["cmd"], "unsubscribe");
  EXPECT_EQ(f.table.size(), 0u);
  EXPECT_EQ(f.send_json(R"({"cmd":"unsubscribe"})")["type"], "ack");  // idempotent
  EXPECT_EQ(f.handler.counters().subscribes, 1u);
  EXPECT_EQ(f.handler.counters().unsubscribes, 1u);
}

TEST(RequestHandler, NoReplyExceedsFourTimesTheRequest) {
  Fixture f;
  for (std::string req : {std::string("x"), std::string("{}"), std::string("[1,2]"), std::string("123456789"),
                          std::string("0123456789"), std::string(R"({"cmd":"x"})"), std::string(R"({"cmd":"subscribe"})"),
                          std::string(R"({"cmd":"version"})"), std::string(R"({"cmd":"unsubscribe"})"),
                          std::string(2000, '{')}) {
    const std::string reply = f.send(req);
    EXPECT_TRUE(reply_fits(reply.size(), std::min<std::size_t>(req.size(), max_request_bytes + 1)))
        << req.substr(0, 20) << " → " << reply;
  }
  // 10 bytes allow the code without msg (40 bytes); 9 bytes allow nothing.
  const nlohmann::json ten = f.send_json("0123456789");
  EXPECT_EQ(ten["code"], "bad_json");
  EXPECT_FALSE(ten.contains("msg"));
  EXPECT_EQ(f.send("123456789"), "");
  // A longer request gets the message too.
  const nlohmann::json longer = f.send_json("this is quite obviously not json");
  EXPECT_EQ(longer["code"], "bad_json");
  EXPECT_TRUE(longer.contains("msg"));
  // subscribe's short form still acks (the detailed ack would be too big).
  const nlohmann::json ack = f.send_json(R"({"cmd":"subscribe"})");
  EXPECT_EQ(ack["type"], "ack");
  EXPECT_FALSE(ack.contains("streams"));
}

TEST(RequestHandler, SourcesOutsideTheAllowListGetNothing) {
  Fixture f;
  f.from = udp::endpoint(make_address("192.168.0.9"), 5000);
  EXPECT_EQ(f.send(R"({"cmd":"status"})"), "");
  EXPECT_EQ(f.send("garbage garbage garbage"), "");
  EXPECT_EQ(f.send(R"({"cmd":"subscribe"})"), "");
  EXPECT_EQ(f.table.size(), 0u);
  EXPECT_EQ(f.handler.counters().refused_sources, 3u);
  EXPECT_EQ(f.handler.counters().requests, 0u);
}

TEST(RequestHandler, FullTableGivesFull) {
  Fixture f;
  f.send(R"({"cmd":"subscribe"})");
  f.from = udp::endpoint(make_address("127.0.0.1"), 5001);
  f.send(R"({"cmd":"subscribe"})");
  f.from = udp::endpoint(make_address("127.0.0.1"), 5002);
  const nlohmann::json e = f.send_json(R"({"cmd":"subscribe","streams":["imu"]})");
  EXPECT_EQ(e["code"], "full");
  EXPECT_EQ(f.handler.counters().full, 1u);
}

TEST(RequestHandler, ErrorsAreRateLimited) {
  Fixture f;
  f.handler.reconfigure(AllowList::parse({"127.0.0.0/8"}), 4);  // per source 1/s
  int replies = 0;
  for (int i = 0; i < 50; ++i) replies += f.send(R"({"cmd":"nope!"})").empty() ? 0 : 1;
  EXPECT_EQ(replies, 1);
  f.now += 1s;
  EXPECT_FALSE(f.send(R"({"cmd":"nope!"})").empty());
  // Good requests are not limited.
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(f.send(R"({"cmd":"version"})").empty());
  EXPECT_EQ(f.handler.counters().errors_suppressed, 49u);
}

TEST(RequestHandler, ReconfigureChangesTheAllowList) {
  Fixture f;
  f.handler.reconfigure(AllowList::parse({"10.0.0.0/8"}), 20);
  EXPECT_EQ(f.send(R"({"cmd":"version"})"), "");
  f.handler.reconfigure(AllowList::parse({"127.0.0.1"}), 20);
  EXPECT_NE(f.send(R"({"cmd":"version"})"), "");
}

}  // namespace
}  // namespace rimu::publish
