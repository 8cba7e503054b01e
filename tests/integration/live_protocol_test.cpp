// Protocol 2 of the control socket against the real rimud (docs/security.md): a subscribe
// gets a challenge until it carries the cookie, a protocol-1 client (cookie-less again and
// again) is told to upgrade,
// the per-host lease limit and request budget hold with their defaults — and forged
// source addresses (a raw socket, as root) bring their victim no stream and no more bytes
// than were forged, nor end an honest subscriber's lease.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "tests/support/background_process.hpp"
#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

constexpr double protocol_test_rate = 43000.0;  // bytes/s: ~800 samples/s, the 40 s test stream in ~5 s

/// live_config with the per-host limits at their defaults (live_config raises them).
nlohmann::json default_limits(nlohmann::json cfg) {
  cfg["publish"].erase("max_leases_per_host");
  cfg["publish"].erase("host_request_rate_per_s");
  cfg["publish"]["allow"] = {"127.0.0.0/8"};
  return cfg;
}

std::optional<nlohmann::json> status_of(const Daemon& d) {
  UdpClient c(0, "127.0.0.200");
  return c.request(d.control_port(), R"({"cmd":"status"})", 2000ms);
}

TEST(LiveProtocol, ASubscribeGetsAChallengeAndStreamsOnlyWithTheCookie) {
  TempDir dir;
  StreamServer server(test_stream(), protocol_test_rate);
  Daemon d(dir, default_limits(live_config(server.port(), free_udp_port())));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient c;
  const std::string first = R"({"cmd":"subscribe","streams":["imu"],"lease_s":10,"cookie":""})";
  c.send_raw_to(d.control_port(), first);
  const auto challenge = c.receive_type("challenge", 2000ms);
  ASSERT_TRUE(challenge) << d.log();
  EXPECT_EQ((*challenge)["v"], 1);
  EXPECT_LE(challenge->dump().size(), 4 * first.size());
  const auto st = status_of(d);
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["counters"]["subscribers"], 0) << "no stream before the cookie";
  EXPECT_GE((*st)["counters"]["challenges"].get<int>(), 1);
  nlohmann::json with = nlohmann::json::parse(first);
  with["cookie"] = (*challenge)["cookie"];
  c.send_raw_to(d.control_port(), with.dump());
  const auto ack = c.receive_type("ack", 2000ms);
  ASSERT_TRUE(ack);
  EXPECT_EQ((*ack)["cmd"], "subscribe");
  server.go();
  EXPECT_TRUE(c.receive_type("imu", 10s)) << d.log();
}

TEST(LiveProtocol, AProtocol1ClientIsToldToUpgrade) {
  TempDir dir;
  StreamServer server(test_stream(), protocol_test_rate);
  Daemon d(dir, default_limits(live_config(server.port(), free_udp_port())));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient c;
  // A protocol-1 client renews without ever answering the challenges it gets: the third
  // cookie-less subscribe within 30 s is told to upgrade.
  const std::string p1 = R"({"cmd":"subscribe","streams":["imu","status","event"],"lease_s":10})";
  for (int i = 0; i < 2; ++i) {
    c.send_raw_to(d.control_port(), p1);
    ASSERT_TRUE(c.receive_type("challenge", 2000ms)) << d.log();
  }
  c.send_raw_to(d.control_port(), p1);
  const auto e = c.receive_type("error", 2000ms);
  ASSERT_TRUE(e);
  EXPECT_EQ((*e)["code"], "upgrade");
  EXPECT_NE((*e)["msg"].get<std::string>().find("protocol 2"), std::string::npos) << *e;
  const auto st = status_of(d);
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["counters"]["subscribers"], 0);
  EXPECT_EQ((*st)["counters"]["refused_proto"], 1);
}

TEST(LiveProtocol, AtMostFourLeasesPerHostByDefault) {
  TempDir dir;
  StreamServer server(test_stream(), protocol_test_rate);
  Daemon d(dir, default_limits(live_config(server.port(), free_udp_port())));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  std::vector<std::unique_ptr<UdpClient>> clients;
  for (int i = 0; i < 5; ++i) clients.push_back(std::make_unique<UdpClient>(0, "127.0.0.3"));
  for (int i = 0; i < 4; ++i) {
    const auto r = clients[static_cast<std::size_t>(i)]->request(d.control_port(), subscribe_request({"event"}), 2000ms);
    ASSERT_TRUE(r);
    EXPECT_EQ((*r)["type"], "ack") << i;
  }
  const auto refused = clients[4]->request(d.control_port(), subscribe_request({"event"}), 2000ms);
  ASSERT_TRUE(refused);
  EXPECT_EQ((*refused)["code"], "host_full");
  UdpClient elsewhere(0, "127.0.0.4");
  EXPECT_EQ(elsewhere.request(d.control_port(), subscribe_request({"event"}), 2000ms)->value("type", ""), "ack");
  const auto st = status_of(d);
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["counters"]["subscribers"], 5);
  EXPECT_EQ((*st)["counters"]["refused_host_full"], 1);
}

TEST(LiveProtocol, OneHostCannotUseUpTheBudgetOfTheOthers) {
  TempDir dir;
  StreamServer server(test_stream(), protocol_test_rate);
  Daemon d(dir, default_limits(live_config(server.port(), free_udp_port())));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient noisy(0, "127.0.0.5");
  const auto start = Clock::now();
  for (int i = 0; i < 500; ++i) noisy.send_raw_to(d.control_port(), R"({"cmd":"version"})");
  int replies = 0;
  while (noisy.receive(300ms)) ++replies;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_GE(replies, 1);
  EXPECT_LE(replies, static_cast<int>(20 + 20 * elapsed) + 1) << "20 a second and host, burst 20";
  UdpClient quiet(0, "127.0.0.6");
  const auto v = quiet.request(d.control_port(), R"({"cmd":"version"})", 1000ms);
  ASSERT_TRUE(v) << "another host is still served";
  EXPECT_EQ((*v)["proto"], 2);
  const auto st = status_of(d);
  ASSERT_TRUE(st);
  // (The kernel may drop some of the burst at the socket's buffer: those are not counted.)
  EXPECT_GE((*st)["counters"]["refused_rate"].get<int>(), 1);
  EXPECT_LE((*st)["counters"]["refused_rate"].get<int>() + replies, 500);
}

// ---- forged sources ---------------------------------------------------------------------

/// A raw IPv4 socket that sends UDP datagrams with any source address (needs CAP_NET_RAW).
class ForgingSocket {
 public:
  ForgingSocket() : fd_(::socket(AF_INET, SOCK_RAW | SOCK_CLOEXEC, IPPROTO_RAW)), errno_(errno) {}
  ~ForgingSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  int error() const { return errno_; }
  /// Sends `payload` as if from src:sport to 127.0.0.1:dport.
  bool send(const char* src, std::uint16_t sport, std::uint16_t dport, const std::string& payload) const {
    std::vector<unsigned char> p(sizeof(iphdr) + sizeof(udphdr) + payload.size());
    auto* ip = reinterpret_cast<iphdr*>(p.data());
    ip->version = 4;
    ip->ihl = 5;
    ip->ttl = 64;
    ip->protocol = IPPROTO_UDP;
    ip->tot_len = htons(static_cast<std::uint16_t>(p.size()));
    ::inet_pton(AF_INET, src, &ip->saddr);
    ::inet_pton(AF_INET, "127.0.0.1", &ip->daddr);  // the kernel fills id and checksum
    auto* udp = reinterpret_cast<udphdr*>(p.data() + sizeof(iphdr));
    udp->source = htons(sport);
    udp->dest = htons(dport);
    udp->len = htons(static_cast<std::uint16_t>(sizeof(udphdr) + payload.size()));
    udp->check = 0;  // none (allowed over IPv4)
    std::memcpy(p.data() + sizeof(iphdr) + sizeof(udphdr), payload.data(), payload.size());
    sockaddr_in to{};
    to.sin_family = AF_INET;
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    return ::sendto(fd_, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
           static_cast<ssize_t>(p.size());
  }

 private:
  int fd_;
  int errno_;
};

TEST(LiveProtocol, ForgedSubscribesBringTheVictimNoStream) {
  ForgingSocket forge;
  if (!forge.ok())
    GTEST_SKIP() << "forging source addresses needs a raw socket (root or CAP_NET_RAW): " << std::strerror(forge.error());
  TempDir dir;
  StreamServer server(test_stream(), protocol_test_rate);
  nlohmann::json cfg = default_limits(live_config(server.port(), free_udp_port()));
  cfg["publish"]["error_rate_per_s"] = 1000;  // the most a reflection could get
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient victim(0, "127.0.0.9");  // never sends anything
  UdpClient witness(0, "127.0.0.1");
  ASSERT_EQ(witness.request(d.control_port(), subscribe_request({"imu", "status", "event"}))->value("type", ""), "ack");
  Collector seen(witness);
  server.go();
  ASSERT_TRUE(seen.wait_count("imu", 100, catch_up)) << d.log();

  // What the issue's reporter sent (subscribes to continuous, 60 s leases), and every
  // other way to ask for data without the victim's cookie; and, claiming the witness's
  // own address and port, an unsubscribe and a renewal with forged cookies.
  const std::string forged[] = {
      R"({"cmd":"subscribe","streams":["imu","status","event"],"lease_s":60})",
      R"({"cmd":"subscribe","streams":["imu","status","event"],"lease_s":60,"cookie":""})",
      R"({"cmd":"subscribe","streams":["imu","imu_raw"],"lease_s":60,"cookie":"00112233445566778899aabbccddeeff"})",
      R"({"cmd":"status","cookie":""})",
      R"({"cmd":"status"})",
  };
  std::size_t bytes_forged = 0, sent = 0;
  for (int round = 0; round < 60; ++round) {
    for (const std::string& f : forged) {
      ASSERT_TRUE(forge.send("127.0.0.9", victim.port(), d.control_port(), f)) << std::strerror(errno);
      bytes_forged += f.size();
      ++sent;
    }
    forge.send("127.0.0.1", witness.port(), d.control_port(), R"({"cmd":"unsubscribe","cookie":""})");
    forge.send("127.0.0.1", witness.port(), d.control_port(),
               R"({"cmd":"unsubscribe","cookie":"ffeeddccbbaa99887766554433221100"})");
    std::this_thread::sleep_for(2ms);  // paced: the control socket's buffer is not what is tested
  }
  // The whole stream plays out: time for anything rimud would send the victim.
  ASSERT_TRUE(seen.wait_event("link_down", catch_up)) << d.log();  // after every imu message

  std::size_t datagrams = 0, bytes = 0;
  while (const auto m = victim.receive(200ms)) {
    ++datagrams;
    bytes += m->size();
    const nlohmann::json j = nlohmann::json::parse(*m, nullptr, false);
    ASSERT_TRUE(j.is_object()) << *m;
    const std::string type = j.value("type", "");
    EXPECT_TRUE(type == "challenge" || type == "error") << "the victim got " << *m;
  }
  EXPECT_LE(bytes, bytes_forged) << datagrams << " datagrams: the forged requests bought more than they cost";
  // The witness kept its lease through the forged unsubscribes: no gap in its imu.
  const auto imu = seen.messages("imu");
  ASSERT_GT(imu.size(), 3000u);
  for (std::size_t i = 1; i < imu.size(); ++i)
    ASSERT_EQ(imu[i]["seq"].get<std::uint64_t>(), imu[i - 1]["seq"].get<std::uint64_t>() + 1) << "at " << i;
  const auto st = status_of(d);
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["counters"]["subscribers"], 1) << "only the witness";
  const nlohmann::json& c = (*st)["counters"];
  EXPECT_GE(c["refused_cookie"].get<std::size_t>() + c["refused_proto"].get<std::size_t>() +
                c["refused_rate"].get<std::size_t>(),
            sent);
}

}  // namespace
}  // namespace rimu::test
