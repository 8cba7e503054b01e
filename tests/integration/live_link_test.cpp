// The link of the real rimud: the stream source goes away and comes back — rimud
// reconnects without restarting, says link_down / link_up, and output resumes; with
// bounded retries and nothing to connect to it exits 69.
#include <gtest/gtest.h>

#include <csignal>

#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

TEST(LiveLink, ReconnectsAfterTheSourceIsKilledAndRestarted) {
  TempDir dir;
  // A reserved port: nothing else can take it while the source is away.
  const std::uint16_t port = free_tcp_port();
  auto server = std::make_unique<StreamServer>(test_stream(), paced(110000.0), port);
  Daemon d(dir, live_config(port, free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient sub;
  ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"imu", "event"})));
  Collector c(sub);
  server->go();
  ASSERT_TRUE(c.wait_count("imu", 1000, catch_up)) << d.log();
  server.reset();  // killed mid-stream
  ASSERT_TRUE(c.wait_event("link_down", catch_up)) << d.log();  // after the old stream's last imu
  const std::size_t before = c.count("imu");
  const std::uint64_t last_seq = c.messages("imu").back()["seq"].get<std::uint64_t>();
  // A few failed reconnects (the reconnector's debug line of each repeat).
  ASSERT_TRUE(wait_until([&] { return d.log().find("(attempt 3, next in") != std::string::npos; }, 5s)) << d.log();
  // The source restarts on the same port, playing from the start (the device restarted).
  server = std::make_unique<StreamServer>(test_stream(), paced(110000.0), port);
  server->go();
  ASSERT_TRUE(c.wait_count("imu", before + 1000, catch_up)) << d.log();
  EXPECT_TRUE(d.running());
  const auto names = c.event_names();
  const auto down = std::find(names.begin(), names.end(), "link_down");
  ASSERT_NE(down, names.end());
  const auto up = std::find(down, names.end(), "link_up");
  EXPECT_NE(up, names.end()) << "no link_up after link_down";
  EXPECT_NE(std::find(down, names.end(), "stream_restarted"), names.end());
  // seq keeps counting across the reconnect (checked on every message: when exactly the
  // old stream's last one arrived is up to the machine).
  const auto imu = c.messages("imu");
  for (std::size_t i = 1; i < imu.size(); ++i)
    ASSERT_GT(imu[i]["seq"].get<std::uint64_t>(), imu[i - 1]["seq"].get<std::uint64_t>()) << "message " << i;
  EXPECT_GE(imu.back()["seq"].get<std::uint64_t>(), last_seq + 1000);
  const auto down_ev = c.wait_event("link_down", 0ms);
  EXPECT_NE(down_ev->value("detail", "").find("tcp:127.0.0.1:"), std::string::npos);
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(3s), 0);
}

TEST(LiveLink, BoundedRetriesExhaustedExit69) {
  TempDir dir;
  const std::uint16_t dead = free_tcp_port();  // reserved for this test, nobody listens on it
  nlohmann::json cfg = live_config(dead, free_udp_port());
  cfg["device"]["retries"] = 2;
  Daemon d(dir, cfg);
  const auto code = d.wait(10s);
  ASSERT_TRUE(code) << d.log();
  EXPECT_EQ(*code, 69) << d.log();
  EXPECT_NE(d.log().find("device unavailable"), std::string::npos) << d.log();
}

}  // namespace
}  // namespace rimu::test
