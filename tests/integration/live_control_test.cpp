// The control socket of the real rimud: every bad request kind gets its error code, tiny
// requests get no reply bigger than 4× their size, a flood of bad requests does not slow
// publication, sources outside the allow-list get nothing at all.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

struct Case {
  std::string request;
  std::string code;
};

TEST(LiveControl, EveryBadRequestGetsItsError) {
  TempDir dir;
  StreamServer server(test_stream(), 1e6);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["error_rate_per_s"] = 1000;  // this test is about the codes, not the limit
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient c;
  const std::vector<Case> cases = {
      {"this is not json at all", "bad_json"},
      {R"({"cmd":"subscribe",)", "bad_json"},
      {std::string(1500, ' ') + R"({"cmd":"status"})", "too_large"},
      {R"(["subscribe", "imu"])", "bad_request"},
      {R"({"streams":["imu"],"lease_s":10})", "bad_request"},
      {R"({"cmd":42,"padding":"........"})", "bad_request"},
      {R"({"cmd":"subscribe","streams":"imu"})", "bad_request"},
      {R"({"cmd":"subscribe","streams":[1,2]})", "bad_request"},
      {R"({"cmd":"subscribe","lease_s":"10"})", "bad_request"},
      {R"({"cmd":"subscribe","colour":"blue"})", "bad_request"},
      {R"({"cmd":"status","extra":true})", "bad_request"},
      {R"({"cmd":"reboot","padding":"....."})", "unknown_cmd"},
      {R"({"cmd":"subscribe","streams":["imu","gossip"]})", "bad_stream"},
      {R"({"cmd":"subscribe","streams":[]})", "bad_stream"},
      {R"({"cmd":"subscribe","lease_s":0})", "bad_lease"},
      {R"({"cmd":"subscribe","lease_s":61})", "bad_lease"},
  };
  for (const Case& k : cases) {
    const auto reply = c.request(d.control_port(), k.request, 1000ms);
    ASSERT_TRUE(reply) << "no reply to " << k.request.substr(0, 60);
    EXPECT_EQ((*reply)["type"], "error") << k.request.substr(0, 60);
    EXPECT_EQ((*reply)["v"], 1);
    EXPECT_EQ((*reply)["code"], k.code) << k.request.substr(0, 60);
  }
  // The good ones.
  const auto v = c.request(d.control_port(), R"({"cmd":"version"})");
  ASSERT_TRUE(v);
  EXPECT_EQ((*v)["type"], "version");
  EXPECT_EQ((*v)["proto"], 2);
  const auto st = c.request(d.control_port(), R"({"cmd":"status"})");
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["type"], "status");
  EXPECT_TRUE(st->contains("counters"));
  EXPECT_GE((*st)["counters"]["request_errors"].get<int>(), static_cast<int>(cases.size()));
  EXPECT_TRUE(d.running());
}

TEST(LiveControl, NoReplyIsLargerThanFourTimesItsRequest) {
  TempDir dir;
  StreamServer server(test_stream(), 1e6);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["error_rate_per_s"] = 1000;
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient c;
  for (const std::string req : {"x", "{}", "[1]", "{\"a\":1}", "nonsense!", "0123456789", "not json, but longer",
                                R"({"cmd":"x"})", R"({"cmd":"unsubscribe"})", R"({"cmd":"subscribe"})"}) {
    c.send_raw_to(d.control_port(), req);  // as they are: no cookie added
    const auto reply = c.receive(300ms);
    if (reply) {
      EXPECT_LE(reply->size(), 4 * req.size()) << req << " → " << *reply;
      EXPECT_EQ(nlohmann::json::parse(*reply)["v"], 1);
    }
  }
  c.request(d.control_port(), R"({"cmd":"unsubscribe"})");  // the subscribe above
  while (c.receive(100ms)) {
  }
  // A 10-byte request is enough for the minimal error (code, no msg).
  c.send_to(d.control_port(), "0123456789");
  const auto r = c.receive(500ms);
  ASSERT_TRUE(r);
  EXPECT_EQ(nlohmann::json::parse(*r)["code"], "bad_json");
  // An empty datagram gets nothing: the next reply is the one to the version request sent
  // behind it (the socket's datagrams are handled in order).
  c.send_to(d.control_port(), "");
  c.send_to(d.control_port(), R"({"cmd":"version"})");
  const auto next = c.receive(1000ms);
  ASSERT_TRUE(next);
  EXPECT_EQ(nlohmann::json::parse(*next)["type"], "version") << *next;
  EXPECT_TRUE(d.running());
}

TEST(LiveControl, ErrorRepliesAreRateLimited) {
  TempDir dir;
  StreamServer server(test_stream(), 1e6);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["error_rate_per_s"] = 8;  // per source: 2/s
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient c;
  const auto began = Clock::now();
  for (int i = 0; i < 200; ++i) c.send_to(d.control_port(), R"({"cmd":"nonsense"})");
  // A version request behind them: its reply comes after every error reply rimud sent
  // (sent again should the burst have filled the socket's buffer).
  int replies = 0;
  bool version = false;
  for (int tries = 0; tries < 5 && !version; ++tries) {
    c.send_to(d.control_port(), R"({"cmd":"version"})");
    while (const auto r = c.receive(1000ms)) {
      const std::string type = nlohmann::json::parse(*r).value("type", "");
      if (type == "version") {
        version = true;
        break;
      }
      if (type == "error") ++replies;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - began).count();
  ASSERT_TRUE(version) << "no reply to the version request";
  EXPECT_GE(replies, 1);
  // The source's bucket: 2/s with a burst of 2, over the time it took.
  EXPECT_LE(replies, 2 + 2 * seconds + 1) << seconds << " s";
  // Another source address still gets its errors: the per-source bucket protects it.
  UdpClient other(0, "127.0.0.2");
  const auto r = other.request(d.control_port(), R"({"cmd":"nonsense"})");
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)["code"], "unknown_cmd");
}

TEST(LiveControl, SourcesOutsideTheAllowListGetNothing) {
  TempDir dir;
  StreamServer server(test_stream(), 1e6);
  UdpClient dest;
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["allow"] = {"10.0.0.0/8", "::1/128"};
  Daemon d(dir, cfg);
  // Ready: the log says the control socket is up; requests from 127.0.0.1 are ignored.
  const auto end = Clock::now() + 5s;
  while (d.log().find("control 127.0.0.1:") == std::string::npos && Clock::now() < end) std::this_thread::sleep_for(20ms);
  ASSERT_NE(d.log().find("starting"), std::string::npos) << d.log();
  UdpClient c;
  const std::vector<std::string> requests = {R"({"cmd":"status"})", R"({"cmd":"version"})", "garbage",
                                             subscribe_request({"imu", "status", "event"})};
  for (const std::string& req : requests) {
    EXPECT_FALSE(c.request(d.control_port(), req, 300ms)) << req;
  }
  server.go();
  EXPECT_FALSE(c.receive(500ms)) << "a refused subscribe must not subscribe";
  EXPECT_TRUE(d.running());
}

/// What a subscriber and a flooder saw over the whole test stream, with a flood of bad
/// requests from another socket running from before the playback until rimud has exited.
struct FloodRun {
  std::vector<nlohmann::json> imu;  ///< the subscriber's imu messages
  std::uint64_t sent = 0;           ///< bad requests sent
  std::size_t error_replies = 0;    ///< error replies the flooder received
  double seconds = 0;               ///< how long the flood ran
  nlohmann::json counters;          ///< rimud's status counters after the playback
};

FloodRun publish_under_a_flood(std::size_t expected_imu) {
  FloodRun run;
  TempDir dir;
  StreamServer server(test_stream(), paced(110000.0));
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  if (!d.wait_ready(5s)) return run;
  UdpClient sub;
  if (!sub.request(d.control_port(), subscribe_request({"imu", "event", "status"}))) return run;
  Collector c(sub);
  UdpClient flooder;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::size_t> errors{0};
  const auto began = Clock::now();
  std::thread flood_thread([&] {
    const std::string bad[] = {"{\"cmd\":\"nonsense\"}", "not json at all", std::string(2000, '{'),
                               R"({"cmd":"subscribe","lease_s":"x"})"};
    std::size_t i = 0;
    while (!stop) {
      flooder.send_to(d.control_port(), bad[i++ % 4]);
      ++sent;
      if (i % 64 == 0) std::this_thread::yield();
    }
  });
  std::thread drain_thread([&] {
    while (!stop) {
      const auto r = flooder.receive(20ms);
      if (r && nlohmann::json::parse(*r, nullptr, false).value("type", "") == "error") ++errors;
    }
  });
  // The flood is on before the playback starts …
  const auto flooding = Clock::now() + 5s;
  while (sent < 2000 && Clock::now() < flooding) std::this_thread::yield();
  server.go();
  if (server.wait_played(catch_up) && c.wait_event("link_down", catch_up)) {
    // The next periodic status after the playback (a request would compete with the flood).
    const std::size_t statuses = c.count("status");
    if (c.wait_count("status", statuses + 1, catch_up)) run.counters = c.messages("status").back()["counters"];
    d.signal(SIGTERM);  // the engine finishes: what it still holds is published too
    if (d.wait(catch_up) == 0) c.wait_count("imu", expected_imu, catch_up);
  }
  // … and ends after rimud has exited.
  stop = true;
  flood_thread.join();
  drain_thread.join();
  run.seconds = std::chrono::duration<double>(Clock::now() - began).count();
  run.sent = sent;
  run.error_replies = errors;
  run.imu = c.messages("imu");
  return run;
}

TEST(LiveControl, AFloodOfBadRequestsDoesNotSlowPublication) {
  // What the stream publishes: the same stream replayed (continuous mode, one imu a sample).
  std::vector<nlohmann::json> expected;
  for (nlohmann::json& j : replay(test_stream(), R"({"rm":{"mode":"continuous"}})"))
    if (j["type"] == "imu") expected.push_back(std::move(j));
  ASSERT_GT(expected.size(), 3900u);
  const FloodRun run = publish_under_a_flood(expected.size());
  EXPECT_GE(run.sent, 2000u) << "the flood was no flood";
  ASSERT_TRUE(run.counters.is_object()) << "no status after the playback";
  // rimud saw the flood: handled or refused by the per-host request rate.
  EXPECT_GE(run.counters["requests"].get<std::uint64_t>() + run.counters["refused_rate"].get<std::uint64_t>(), 1000u)
      << run.counters.dump();
  EXPECT_FALSE(run.counters.contains("queue_drops")) << "removed: no stage queues";
  EXPECT_EQ(run.counters["send_errors"], 0) << run.counters.dump();
  // Every imu message arrived, in order, as the replay has it.
  const auto live = without_host_time(run.imu);
  ASSERT_EQ(live.size(), expected.size()) << run.sent << " bad requests sent";
  for (std::size_t i = 0; i < live.size(); ++i) ASSERT_EQ(live[i], expected[i]) << "message " << i;
  // Error replies to the flooder are rate limited: its source's bucket (the default
  // error_rate_per_s 20: 5/s, a burst of 5) over the time the flood ran.
  const double per_source = 5.0;
  EXPECT_LE(static_cast<double>(run.error_replies), per_source + per_source * run.seconds + 1)
      << run.seconds << " s of flood";
  EXPECT_GE(run.error_replies, 1u);
}

}  // namespace
}  // namespace rimu::test
