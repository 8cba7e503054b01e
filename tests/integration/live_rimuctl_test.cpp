// rimuctl watch / status against the real rimud; and rimud configuring the real
// simulator (rimu-sim --tcp answers the MTi-1 config protocol) before it publishes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/support/background_process.hpp"
#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {


std::string daemon_arg(const Daemon& d) { return "127.0.0.1:" + std::to_string(d.control_port()); }

/// Whether a UDP socket is bound to 127.0.0.1:`port` (/proc/net/udp) — for a daemon that
/// answers nobody here, so wait_ready() cannot tell.
bool udp_bound(std::uint16_t port) {
  std::ifstream f("/proc/net/udp");
  std::string line;
  std::getline(f, line);  // header
  char want[32];
  std::snprintf(want, sizeof want, "0100007F:%04X", static_cast<unsigned>(port));
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string slot, local;
    in >> slot >> local;
    if (local == want) return true;
  }
  return false;
}

TEST(LiveRimuctl, StatusPrettyPrintsOneStatus) {
  TempDir dir;
  StreamServer server(test_stream(), 110000.0);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  server.go();
  const ProcessResult r = run_process(bin("rimuctl"), {"status", "--daemon", daemon_arg(d)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(nonempty_lines(r.out).size(), 20u) << "not indented";
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "status");
  EXPECT_EQ(j["link"]["transport"], "tcp:127.0.0.1:" + std::to_string(server.port()));
}

TEST(LiveRimuctl, StatusWithoutAnAnswerSaysSoAndExits1) {
  TempDir dir;
  StreamServer server(test_stream(), 110000.0);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["allow"] = {"10.0.0.0/8"};  // this host gets no answer at all
  Daemon d(dir, cfg);
  // The control socket must be bound, or rimuctl rightly says nothing listens there.
  ASSERT_TRUE(wait_until([&] { return udp_bound(d.control_port()) || !d.running(); }, 20s)) << d.log();
  ASSERT_TRUE(d.running()) << d.log();
  constexpr auto status_timeout = 2s;  // rimuctl status's
  const auto t0 = Clock::now();
  const ProcessResult r = run_process(bin("rimuctl"), {"status", "--daemon", daemon_arg(d)});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_GE(Clock::now() - t0, status_timeout) << "gave up before its timeout";  // timers never fire early
  EXPECT_NE(r.err.find("no reply from 127.0.0.1:"), std::string::npos) << r.err;
  // Nothing there at all (a reserved port): said from the refusal, not after the timeout
  // (that path says "no reply").
  const ProcessResult none = run_process(bin("rimuctl"), {"status", "--daemon", "127.0.0.1:" + std::to_string(free_udp_port())});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("nothing listens on 127.0.0.1:"), std::string::npos) << none.err;
  EXPECT_EQ(run_process(bin("rimuctl"), {"status", "--daemon", "nonsense"}).exit_code, 64);
}

TEST(LiveRimuctl, WatchJsonCountsMessagesAndUnsubscribesOnExit) {
  TempDir dir;
  StreamServer server(test_stream(), 43000.0);
  Daemon d(dir, live_config(server.port(), free_udp_port()));
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  server.go();
  const ProcessResult r =
      run_process(bin("rimuctl"), {"watch", "--daemon", daemon_arg(d), "--json", "--count", "25", "--streams", "imu"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = nonempty_lines(r.out);
  ASSERT_EQ(lines.size(), 25u);
  std::uint64_t last = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json j = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(j["type"], "imu");
    if (i > 0) {
      EXPECT_GT(j["seq"].get<std::uint64_t>(), last);
    }
    last = j["seq"].get<std::uint64_t>();
  }
  UdpClient c;
  const auto st = c.request(d.control_port(), R"({"cmd":"status"})");
  ASSERT_TRUE(st);
  EXPECT_EQ((*st)["counters"]["subscribers"], 0) << "watch did not unsubscribe";
}

TEST(LiveRimuctl, WatchHumanViewSummarisesImu) {
  TempDir dir;
  StreamServer server(test_stream(), 43000.0);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["publish"]["status_period_s"] = 0.2;
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  server.go();
  // ~800 imu/s plus 5 status/s: 1500 messages take about 2 s.
  const ProcessResult r = run_process(bin("rimuctl"), {"watch", "--daemon", daemon_arg(d), "--count", "1500"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t imu = 0, status = 0;
  for (const std::string& l : nonempty_lines(r.out)) {
    EXPECT_EQ(l.find('{'), std::string::npos) << "raw JSON in the human view: " << l;
    if (l.find(" imu ") != std::string::npos) ++imu;
    if (l.find(" status ") != std::string::npos) {
      ++status;
      EXPECT_NE(l.find("°/h"), std::string::npos) << l;
      EXPECT_NE(l.find("frames "), std::string::npos) << l;
    }
  }
  EXPECT_GE(status, 3u) << r.out;
  EXPECT_GE(imu, 1u);
  EXPECT_LE(imu, 8u) << "imu is not summarised to 2 lines/s:\n" << r.out;
}

TEST(LiveSession, ConfiguresTheSimulatorOverTcpBeforePublishing) {
  TempDir dir;
  // rimu-sim plays a stream in real time ×20 on a TCP port and answers the config protocol.
  const std::string port_file = dir.file("port");
  BackgroundProcess sim(bin("rimu-sim"),
                        {"--set", "duration_s=60", "--set", "platform.locked_s=5", "--tcp", "127.0.0.1:0",
                         "--port-file", port_file, "--speed", "20"},
                        dir.file("sim.log"));
  std::string port;
  wait_until(
      [&] {
        std::ifstream f(port_file);
        std::getline(f, port);
        return !port.empty() || !sim.running();
      },
      10s);
  ASSERT_FALSE(port.empty()) << "rimu-sim --tcp did not start: " << sim.log();
  nlohmann::json cfg = live_config(static_cast<std::uint16_t>(std::stoi(port)), free_udp_port());
  cfg["device"]["configure"] = true;
  {
    Daemon d(dir, cfg);
    ASSERT_TRUE(d.wait_ready(5s)) << d.log();
    UdpClient sub;
    ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"imu"})));
    EXPECT_TRUE(sub.receive_type("imu", catch_up)) << d.log();
    const auto st = sub.request(d.control_port(), R"({"cmd":"status"})");
    ASSERT_TRUE(st);
    EXPECT_EQ((*st)["link"]["device_id"], "0E300123") << st->dump();
    EXPECT_EQ((*st)["link"]["product_code"], "MTi-1-8A7G6");
    EXPECT_NE(d.log().find("device configured: MTi-1"), std::string::npos) << d.log();
    d.signal(SIGTERM);
    EXPECT_EQ(d.wait(3s), 0);
  }
  sim.signal(SIGTERM);
  EXPECT_TRUE(sim.wait(5s)) << sim.log();
}

}  // namespace
}  // namespace rimu::test
