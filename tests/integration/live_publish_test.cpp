// The live daemon's publishing through the real rimud, real UDP on loopback, fed by a
// TCP server playing a rimu-sim stream: imu messages flow with increasing seq to every
// subscriber, leases expire and renew, unsubscribe stops, static destinations receive
// without subscribing.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "tests/integration/json_lines.hpp"
#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

constexpr double fast = paced(110000.0);  // bytes/s: ~2000 samples/s, the 40 s stream in ~2 s
constexpr double slow = paced(43000.0);   // ~800 samples/s, ~5 s

void expect_increasing_seq(const std::vector<nlohmann::json>& imu) {
  for (std::size_t i = 1; i < imu.size(); ++i)
    ASSERT_GT(imu[i]["seq"].get<std::uint64_t>(), imu[i - 1]["seq"].get<std::uint64_t>()) << "at " << i;
}

TEST(LivePublish, ImuFlowsToTwoSubscribersWithIncreasingSeq) {
  std::size_t expected = 0;
  for (const nlohmann::json& j : replay(test_stream(), R"({"rm":{"mode":"continuous"}})"))
    if (j["type"] == "imu") ++expected;
  TempDir dir;
  StreamServer server(test_stream(), fast);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient a, b;
  ASSERT_EQ(a.request(d.control_port(), subscribe_request({"imu", "status", "event"}))->value("type", ""), "ack");
  ASSERT_EQ(b.request(d.control_port(), subscribe_request({"imu", "event"}))->value("type", ""), "ack");
  Collector ca(a), cb(b);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up)) << d.log();
  // The server closed: the link_down comes after every imu message of the stream.
  ASSERT_TRUE(ca.wait_event("link_down", catch_up)) << d.log();
  ASSERT_TRUE(cb.wait_event("link_down", catch_up)) << d.log();
  const auto imu_a = ca.messages("imu"), imu_b = cb.messages("imu");
  EXPECT_GT(imu_a.size(), 3900u);
  EXPECT_EQ(imu_a.size(), imu_b.size());
  EXPECT_LE(imu_a.size(), expected);
  expect_increasing_seq(imu_a);
  expect_increasing_seq(imu_b);
  ASSERT_FALSE(imu_a.empty());
  EXPECT_EQ(imu_a.front()["seq"], 0);
  EXPECT_TRUE(imu_a.front().contains("host_time"));
  EXPECT_EQ(cb.count("status"), 0u);  // b did not ask for status
  EXPECT_GE(ca.count("status"), 2u);
  const auto events = ca.event_names();
  EXPECT_NE(std::find(events.begin(), events.end(), "rotation_started"), events.end());
  EXPECT_NE(std::find(events.begin(), events.end(), "link_down"), events.end());
  const nlohmann::json st = ca.messages("status").back();
  EXPECT_EQ(st["link"]["transport"], "tcp:127.0.0.1:" + std::to_string(server.port()));
  EXPECT_EQ(st["counters"]["bad_checksum"], 0);
  EXPECT_EQ(st["counters"]["record_drops"], 0);
  EXPECT_FALSE(st["counters"].contains("queue_drops")) << "removed: no stage queues";
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(3s), 0);
}

TEST(LivePublish, ImuRawGivesEverySampleAsReportedAndOnlyToWhoNamesIt) {
  // What replay --raw writes is the reference: one imu_raw a device sample, seq from 0.
  const std::vector<nlohmann::json> with_raw = replay(test_stream(), "", {"--raw"});
  const std::vector<nlohmann::json> plain = replay(test_stream(), "");
  const auto reference = of_type(with_raw, "imu_raw");
  ASSERT_GT(reference.size(), 3900u);
  EXPECT_TRUE(of_type(plain, "imu_raw").empty()) << "replay writes imu_raw only with --raw";
  EXPECT_EQ(of_type(with_raw, "imu"), of_type(plain, "imu")) << "--raw changes nothing else";
  TempDir dir;
  StreamServer server(test_stream(), fast);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient raw, imu_only;
  const auto ack = raw.request(d.control_port(), subscribe_request({"imu_raw", "event"}));
  ASSERT_EQ(ack->value("type", ""), "ack") << ack->dump();
  ASSERT_EQ(imu_only.request(d.control_port(), subscribe_request({"imu", "event"}))->value("type", ""), "ack");
  Collector cr(raw), ci(imu_only);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up)) << d.log();
  ASSERT_TRUE(cr.wait_event("link_down", catch_up)) << d.log();  // after every sample's message
  ASSERT_TRUE(ci.wait_event("link_down", catch_up)) << d.log();
  const auto got = cr.messages("imu_raw");
  EXPECT_EQ(cr.count("imu"), 0u) << "an imu_raw subscriber gets no imu";
  EXPECT_EQ(ci.count("imu_raw"), 0u) << "an imu subscriber gets no imu_raw";
  EXPECT_GT(ci.count("imu"), 3900u);
  ASSERT_EQ(got.size(), reference.size()) << "one message a device sample";
  expect_increasing_seq(got);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i]["seq"], i);
    EXPECT_TRUE(got[i].contains("host_time")) << "live: host time";
    nlohmann::json a = got[i];
    a.erase("host_time");
    ASSERT_EQ(a, reference[i]) << "sample " << i << ": the values as reported";
  }
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(3s), 0);
}

TEST(LivePublish, UnsubscribeStopsTheFlow) {
  TempDir dir;
  StreamServer server(test_stream(), slow);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient a, witness;
  ASSERT_EQ(a.request(d.control_port(), subscribe_request({"imu"}))->value("type", ""), "ack");
  ASSERT_EQ(witness.request(d.control_port(), subscribe_request({"imu"}))->value("type", ""), "ack");
  server.go();
  ASSERT_TRUE(a.receive_type("imu", 5s)) << d.log();
  const auto ack = a.request(d.control_port(), R"({"cmd":"unsubscribe"})");
  ASSERT_TRUE(ack);
  EXPECT_EQ((*ack)["type"], "ack");
  EXPECT_EQ((*ack)["cmd"], "unsubscribe");
  while (a.receive(50ms)) {
  }  // what was already on its way
  Collector w(witness);
  EXPECT_FALSE(a.receive_type("imu", 700ms));
  EXPECT_GT(w.count("imu"), 100u);  // … while the stream still flows
}

TEST(LivePublish, LeaseExpiresAndRenewalKeepsItAlive) {
  // The expiry is read off the daemon's own status (its subscriber count), not off a clock
  // of the test's: the lapsing client's 1 s lease has run out when a status says 1.
  TempDir dir;
  StreamServer server(test_stream(), slow);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient lapsing, renewing;
  ASSERT_EQ(lapsing.request(d.control_port(), subscribe_request({"imu"}, 1))->value("type", ""), "ack");
  const auto ack = renewing.request(d.control_port(), subscribe_request({"imu", "status"}, 1));
  ASSERT_TRUE(ack);
  EXPECT_EQ((*ack)["lease_s"], 1.0);
  server.go();
  // Both renew every 0.1 s (a tenth of the lease); the lapsing client stops once it has had
  // an imu message. Then until the daemon reports one subscriber, and until the renewing
  // client has had 100 more imu messages.
  bool lapsing_got_imu = false;
  std::size_t subscribers_seen_max = 0;
  bool lapsed = false;
  std::size_t renewing_after = 0;
  const auto deadline = Clock::now() + catch_up;
  while (Clock::now() < deadline && renewing_after <= 100) {
    renewing.send_to(d.control_port(), subscribe_request({"imu", "status"}, 1));
    if (!lapsing_got_imu) {
      lapsing.send_to(d.control_port(), subscribe_request({"imu"}, 1));
      while (const auto m = lapsing.receive(1ms)) {
        const nlohmann::json j = nlohmann::json::parse(*m, nullptr, false);
        if (j.is_object() && j.value("type", "") == "imu") lapsing_got_imu = true;
      }
    }
    const auto until = Clock::now() + 100ms;
    while (Clock::now() < until) {
      const auto m = renewing.receive(20ms);
      if (!m) continue;
      const nlohmann::json j = nlohmann::json::parse(*m, nullptr, false);
      if (!j.is_object()) continue;
      if (j.value("type", "") == "status") {
        const std::size_t n = j["counters"].value("subscribers", std::size_t{0});
        subscribers_seen_max = std::max(subscribers_seen_max, n);
        if (n == 1 && lapsing_got_imu && subscribers_seen_max == 2) lapsed = true;
      } else if (lapsed && j.value("type", "") == "imu") {
        ++renewing_after;
      }
    }
  }
  ASSERT_TRUE(lapsing_got_imu) << d.log();
  EXPECT_EQ(subscribers_seen_max, 2u) << "both subscriptions were never counted";
  ASSERT_TRUE(lapsed) << "no status with 1 subscriber: the 1 s lease did not expire\n" << d.log();
  EXPECT_GT(renewing_after, 100u) << "renewal did not keep the subscription";
  while (lapsing.receive(20ms)) {
  }  // what was on its way before the expiry
  EXPECT_FALSE(lapsing.receive_type("imu", 500ms)) << "imu after the lease expired";
}

TEST(LivePublish, StaticDestinationsReceiveWithoutSubscribing) {
  TempDir dir;
  StreamServer server(test_stream(), fast);
  UdpClient dest;
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["destinations"] = {"127.0.0.1:" + std::to_string(dest.port())};
  cfg["publish"]["destination_streams"] = {"imu", "event"};
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  Collector c(dest);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up));
  ASSERT_TRUE(c.wait_event("link_down", catch_up)) << d.log();  // after every imu message
  EXPECT_GT(c.count("imu"), 3900u);
  expect_increasing_seq(c.messages("imu"));
  EXPECT_EQ(c.count("status"), 0u);  // not among the destination streams
  EXPECT_GT(c.count("event"), 0u);
}

TEST(LivePublish, MulticastDestinationReceivesWithItsTtl) {
  // Join a group on this host (multicast loops back to local members by default).
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::uint16_t port = ntohs(a.sin_port);
  ip_mreq m{};
  ::inet_pton(AF_INET, "239.255.42.42", &m.imr_multiaddr);
  m.imr_interface.s_addr = htonl(INADDR_ANY);
  if (::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
    ::close(fd);
    GTEST_SKIP() << "this host cannot join a multicast group: " << std::strerror(errno);
  }
  sockaddr_in group{};
  group.sin_family = AF_INET;
  group.sin_port = htons(port);
  group.sin_addr = m.imr_multiaddr;
  if (::sendto(fd, "probe", 5, 0, reinterpret_cast<sockaddr*>(&group), sizeof group) < 0) {
    ::close(fd);
    GTEST_SKIP() << "no route for multicast on this host: " << std::strerror(errno);
  }
  TempDir dir;
  StreamServer server(test_stream(), fast);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["destinations"] = {"239.255.42.42:" + std::to_string(port)};
  cfg["publish"]["multicast_ttl"] = 0;  // never leaves this host
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  server.go();
  std::size_t imu = 0;
  const auto end = Clock::now() + catch_up;
  char buf[65536];
  while (Clock::now() < end && imu < 1000) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n > 0 && std::string_view(buf, static_cast<std::size_t>(n)).find("\"type\":\"imu\"") != std::string_view::npos) ++imu;
  }
  ::close(fd);
  EXPECT_GE(imu, 1000u) << d.log();
}

TEST(LivePublish, MaxSubscribersRefusesTheNextWithFull) {
  TempDir dir;
  StreamServer server(test_stream(), fast);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["max_subscribers"] = 1;
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient a, b;
  EXPECT_EQ(a.request(d.control_port(), subscribe_request({"event"}))->value("type", ""), "ack");
  const auto refused = b.request(d.control_port(), subscribe_request({"event"}));
  ASSERT_TRUE(refused);
  EXPECT_EQ((*refused)["type"], "error");
  EXPECT_EQ((*refused)["code"], "full");
  EXPECT_EQ(a.request(d.control_port(), subscribe_request({"event"}))->value("type", ""), "ack") << "renewal when full";
}

}  // namespace
}  // namespace rimu::test
