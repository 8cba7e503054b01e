// publish.metrics on the real rimud: the page agrees with `status`, and a SIGHUP applies a
// new publish.allow to the listener while a new publish.metrics waits for a restart.
// (tests/integration/prometheus/run.py has the real Prometheus server scraping it.)
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

/// The whole response to `GET path` ("" when the connection was refused or closed at once,
/// nullopt when nothing came and nothing closed within 2 s).
std::optional<std::string> lm_get(std::uint16_t port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string out;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string req = "GET " + path + " HTTP/1.1\r\nHost: localhost\r\n\r\n";
    (void)::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
    char buf[4096];
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n == 0 || (n < 0 && errno == ECONNRESET)) break;
      if (n < 0) {
        ::close(fd);
        return std::nullopt;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return out;
}

/// Polls `condition` every 20 ms until true or `timeout` (the TSan subset has no
/// background_process.cpp, whose wait_until this is).
bool lm_wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    if (condition()) return true;
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(20ms);
  }
}

/// The value of an unlabelled (or fully labelled: `name{…}`) sample, or −1.
double lm_value(const std::string& page, const std::string& series) {
  std::istringstream in(page);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  return -1.0;
}

TEST(LiveMetrics, ThePageAgreesWithStatusAndReloadsTheAllowList) {
  TempDir dir;
  StreamServer server(test_stream(), 200000.0);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  const std::uint16_t port = free_tcp_port();
  cfg["publish"]["metrics"] = "127.0.0.1:" + std::to_string(port);
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient sub;
  ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"event"})));
  Collector events(sub);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up));
  ASSERT_TRUE(events.wait_event("link_down", catch_up)) << d.log();

  // The stream is over, the counters stand still: the page says what status says (the
  // state may still turn to no_data: asked again until both agree). Asked from a socket of
  // its own: the Collector's thread reads `sub` and would take the reply.
  UdpClient asker;
  std::optional<nlohmann::json> status;
  std::string page;
  ASSERT_TRUE(lm_wait_until(
      [&] {
        status = asker.request(d.control_port(), R"({"cmd":"status"})");
        if (!status || (*status)["type"] != "status") return false;
        page = lm_get(port, "/metrics").value_or("");
        const std::string state = (*status)["state"];
        return lm_value(page, "rimu_frames_total") == (*status)["counters"]["frames"].get<double>() &&
               lm_value(page, "rimu_rm_state{state=\"" + state + "\"}") == 1.0;
      },
      catch_up))
      << (status ? status->dump() : "no status") << "\n" << page.substr(0, 3000);
  EXPECT_GT(lm_value(page, "rimu_frames_total"), 1000.0);
  EXPECT_EQ(page.rfind("HTTP/1.1 200 OK\r\n", 0), 0u);
  EXPECT_EQ(lm_value(page, "rimu_samples_total"), (*status)["counters"]["samples"].get<double>());
  EXPECT_EQ(lm_value(page, "rimu_subscribers"), 1.0);
  EXPECT_EQ(lm_value(page, "rimu_link_up"), 0.0);
  EXPECT_EQ(lm_get(port, "/").value_or("").rfind("HTTP/1.1 404 ", 0), 0u);

  // SIGHUP: an allow-list without loopback applies to the listener at once; a new
  // publish.metrics needs a restart (the listener stays where it is).
  nlohmann::json next = cfg;
  next["publish"]["allow"] = {"10.0.0.0/8"};
  next["publish"]["metrics"] = "127.0.0.1:" + std::to_string(free_tcp_port());
  d.rewrite_config(next);
  d.signal(SIGHUP);
  const auto restart = events.wait_event("reload_needs_restart", catch_up);
  ASSERT_TRUE(restart) << d.log();
  EXPECT_NE(restart->value("detail", "").find("/publish/metrics"), std::string::npos) << restart->dump();
  EXPECT_EQ(lm_get(port, "/metrics"), std::optional<std::string>("")) << "served outside publish.allow";
  next["publish"]["allow"] = {"127.0.0.1"};
  d.rewrite_config(next);
  d.signal(SIGHUP);
  // Polls that come before the reload has applied are refused too (and counted).
  int refused_polls = 0;
  ASSERT_TRUE(lm_wait_until(
      [&] {
        page = lm_get(port, "/metrics").value_or("");
        const bool served = page.rfind("HTTP/1.1 200 ", 0) == 0;
        if (!served) ++refused_polls;
        return served;
      },
      3s))
      << d.log();
  EXPECT_EQ(lm_value(page, "rimu_metrics_refused_sources_total"), 1.0 + refused_polls);
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(3s), 0) << d.log();
}

TEST(LiveMetrics, APortInUseIsExit71NamingTheKey) {
  TempDir dir;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  nlohmann::json cfg = live_config(1, free_udp_port());
  cfg["publish"]["metrics"] = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  Daemon d(dir, cfg);
  EXPECT_EQ(d.wait(5s), 71) << d.log();
  EXPECT_NE(d.log().find("cannot listen for metrics on 127.0.0.1:" + std::to_string(ntohs(a.sin_port))),
            std::string::npos)
      << d.log();
  EXPECT_NE(d.log().find("publish.metrics"), std::string::npos) << d.log();
  ::close(fd);
}

}  // namespace
}  // namespace rimu::test
