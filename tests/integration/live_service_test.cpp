// rimud as a service: SIGTERM stops it cleanly within 2 s with the recording flushed; a
// recorded session replays to the same imu messages; SIGHUP applies live settings and
// reports the ones needing a restart; sd_notify messages arrive in the right order.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "tests/integration/live_harness.hpp"

namespace rimu::test {
namespace {

std::string concatenated_recording(const std::string& dir, std::size_t* files = nullptr) {
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir)) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  std::string all;
  for (const auto& p : paths) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    all += ss.str();
  }
  if (files) *files = paths.size();
  return all;
}

// The bound is the contract's: the units' TimeoutStopSec=5 (systemd/rimud.service), after
// which systemd kills rimud and a recording's tail would be lost.
TEST(LiveService, SigtermExitsZeroWithinTheUnitsStopTimeoutWithTheRecordingFlushed) {
  TempDir dir;
  StreamServer server(test_stream(), 200000.0);
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["record"] = {{"directory", dir.file("rec")}};
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient sub;
  ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"event"})));
  Collector events(sub);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up));
  // The device closed the link after the whole stream: rimud has read every byte of it.
  ASSERT_TRUE(events.wait_event("link_down", catch_up)) << d.log();
  const auto t0 = Clock::now();
  d.signal(SIGTERM);
  const auto code = d.wait(5s);
  const auto took = Clock::now() - t0;
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM\n" << d.log();
  EXPECT_EQ(*code, 0) << d.log();
  EXPECT_LT(took, 5s);
  const std::string recorded = concatenated_recording(dir.file("rec"));
  EXPECT_EQ(recorded.size(), test_stream().size());
  EXPECT_TRUE(recorded == test_stream()) << "the recording is not the stream";
}

TEST(LiveService, ARecordedSessionReplaysToTheSameImuMessages) {
  TempDir dir;
  StreamServer server(test_stream(), paced(110000.0));
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  cfg["rm"]["mode"] = "increment";
  cfg["record"] = {{"directory", dir.file("rec")}, {"rotate_mb", 0.05}};  // ~50 kB files
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient sub;
  ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"imu", "event"})));
  Collector c(sub);
  server.go();
  ASSERT_TRUE(server.wait_played(catch_up));
  ASSERT_TRUE(c.wait_event("link_down", catch_up));
  d.signal(SIGTERM);  // the engine finishes: what it still holds is published too
  ASSERT_EQ(d.wait(catch_up), 0) << d.log();
  std::size_t files = 0;
  const std::string recorded = concatenated_recording(dir.file("rec"), &files);
  EXPECT_GE(files, 4u) << "rotation";
  std::vector<nlohmann::json> replayed;
  for (nlohmann::json& j : replay(recorded, R"({"rm":{"mode":"increment"}})"))
    if (j["type"] == "imu") replayed.push_back(std::move(j));
  ASSERT_GT(replayed.size(), 50u);
  // rimud has exited: every message it sent is in the subscriber's socket; one more would
  // show as a size mismatch below (the wait returns at the replay's count).
  c.wait_count("imu", replayed.size(), catch_up);
  const auto live = without_host_time(c.messages("imu"));
  ASSERT_EQ(live.size(), replayed.size());
  for (std::size_t i = 0; i < live.size(); ++i) ASSERT_EQ(live[i], replayed[i]) << "message " << i;
}

TEST(LiveService, SighupAppliesLiveSettingsAndReportsTheOthers) {
  TempDir dir;
  StreamServer server(test_stream(), paced(43000.0));
  server.set_max_plays(1000);  // data flows (played again on each reconnect) however long the steps take
  UdpClient dest;
  nlohmann::json cfg = live_config(server.port(), free_udp_port());
  Daemon d(dir, cfg);
  ASSERT_TRUE(d.wait_ready(5s)) << d.log();
  UdpClient sub;
  ASSERT_TRUE(sub.request(d.control_port(), subscribe_request({"event", "imu"})));
  Collector events(sub);
  Collector at_dest(dest);
  server.go();
  // Data flows to the subscriber: a destination configured now would have had it too.
  ASSERT_TRUE(events.wait_count("imu", 50, catch_up)) << d.log();
  EXPECT_EQ(at_dest.count("imu"), 0u);
  const std::uint64_t last_before_reload = events.messages("imu").back()["seq"].get<std::uint64_t>();
  // A live change (a destination) and a restart-only one (rm.mode, device.tcp.port).
  nlohmann::json next = cfg;
  next["publish"]["destinations"] = {"127.0.0.1:" + std::to_string(dest.port())};
  next["rm"]["mode"] = "paper";
  next["device"]["tcp"]["port"] = 1;
  d.rewrite_config(next);
  d.signal(SIGHUP);
  const auto reloaded = events.wait_event("config_reloaded", catch_up);
  ASSERT_TRUE(reloaded) << d.log();
  EXPECT_NE(reloaded->value("detail", "").find("/publish/destinations"), std::string::npos) << reloaded->dump();
  const auto restart = events.wait_event("reload_needs_restart", catch_up);
  ASSERT_TRUE(restart);
  EXPECT_NE(restart->value("detail", "").find("/rm/mode"), std::string::npos) << restart->dump();
  EXPECT_NE(restart->value("detail", "").find("/device/tcp/port"), std::string::npos) << restart->dump();
  ASSERT_TRUE(at_dest.wait_count("imu", 50, catch_up)) << "the new destination receives nothing";
  // Still continuous (one imu per sample) and still on the old port: not half-applied.
  const auto imu = at_dest.messages("imu");
  EXPECT_EQ(imu.back()["mode"], "continuous");
  // The destination received nothing from before the reload.
  EXPECT_GT(imu.front()["seq"].get<std::uint64_t>(), last_before_reload);
  // A config that does not parse changes nothing.
  {
    std::ofstream f(d.config_path());
    f << "{ this is not json";
  }
  d.signal(SIGHUP);
  const auto failed = events.wait_event("reload_failed", catch_up);
  ASSERT_TRUE(failed) << d.log();
  const std::size_t n = at_dest.count("imu");
  EXPECT_TRUE(at_dest.wait_count("imu", n + 20, catch_up)) << "the destination stopped after a failed reload";
  EXPECT_TRUE(d.running());
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(3s), 0);
}

/// An AF_UNIX datagram socket standing in for systemd's notify socket.
class NotifySocket {
 public:
  explicit NotifySocket(std::string path) : path_(std::move(path)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~NotifySocket() { ::close(fd_); }
  /// Every message received during the next `duration` (for what must not come: a slow
  /// machine makes it fewer, never more).
  std::vector<std::string> drain(std::chrono::milliseconds duration) {
    return collect([](const std::string&) { return false; }, duration);
  }
  /// Every message up to and including the first for which `until` is true, or all that
  /// came in `deadline` if none was (the caller checks the last one).
  std::vector<std::string> collect(const std::function<bool(const std::string&)>& until,
                                   std::chrono::milliseconds deadline) {
    std::vector<std::string> out;
    const auto end = Clock::now() + deadline;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      if (left.count() <= 0) return out;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return out;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      out.emplace_back(buf, static_cast<std::size_t>(n));
      if (until(out.back())) return out;
    }
  }
  /// Messages up to the first that contains `what` (deadline: `deadline`).
  std::vector<std::string> until_has(const std::string& what, std::chrono::milliseconds deadline) {
    return collect([&](const std::string& m) { return m.find(what) != std::string::npos; }, deadline);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

bool has(const std::vector<std::string>& v, const std::string& what) {
  for (const std::string& m : v)
    if (m.find(what) != std::string::npos) return true;
  return false;
}

TEST(LiveService, SdNotifyReadyWatchdogOnlyWithDataStopping) {
  // What must come is waited for (with a deadline); what must not is looked for in a window
  // (a slow machine makes it less likely to come, never more), bounded by the daemon's own
  // messages where it can be.
  TempDir dir;
  NotifySocket notify(dir.file("notify.sock"));
  StreamServer server(test_stream(), 43000.0);
  Daemon d(dir, live_config(server.port(), free_udp_port()),
           {{"NOTIFY_SOCKET", notify.path()}, {"WATCHDOG_USEC", "200000"}});
  // Before data: READY (and STATUS) first, then no WATCHDOG=1 for 1 s (it would come every
  // 100 ms if the gate let it through).
  std::vector<std::string> before = notify.until_has("READY=1", 10s);
  ASSERT_FALSE(before.empty()) << d.log();
  EXPECT_NE(before.front().find("READY=1"), std::string::npos) << before.front();
  for (const std::string& m : notify.drain(1000ms)) before.push_back(m);
  EXPECT_FALSE(has(before, "WATCHDOG=1")) << "watchdog pinged without data";
  EXPECT_FALSE(has(before, "STOPPING=1"));
  // Data flows: WATCHDOG=1, and a STATUS= update.
  server.go();
  std::vector<std::string> during = notify.until_has("WATCHDOG=1", catch_up);
  ASSERT_TRUE(has(during, "WATCHDOG=1")) << d.log();
  if (!has(during, "STATUS=")) during = notify.until_has("STATUS=", catch_up);
  EXPECT_TRUE(has(during, "STATUS=")) << "no STATUS= update";
  // Reload: RELOADING=1 then READY=1.
  d.signal(SIGHUP);
  std::vector<std::string> reload = notify.until_has("RELOADING=1", catch_up);
  ASSERT_TRUE(has(reload, "RELOADING=1")) << d.log();
  const std::vector<std::string> ready = notify.until_has("READY=1", catch_up);
  EXPECT_TRUE(has(ready, "READY=1")) << "no READY=1 after RELOADING=1\n" << d.log();
  // The data ends and the device goes away: STATUS= says the link is down. By then every
  // sample has been counted (one thread reads, counts and pings), so at most the ping for
  // data since the last one follows; with data gone no more (every 100 ms otherwise).
  ASSERT_TRUE(server.wait_played(catch_up));
  server.stop();
  const std::vector<std::string> down = notify.until_has("link down", catch_up);
  ASSERT_TRUE(has(down, "link down")) << d.log();
  const std::vector<std::string> quiet = notify.drain(800ms);
  EXPECT_LE(std::count_if(quiet.begin(), quiet.end(),
                          [](const std::string& m) { return m.find("WATCHDOG=1") != std::string::npos; }),
            1)
      << "watchdog pinged without data";
  // Stop: STOPPING=1 and no READY after it.
  d.signal(SIGTERM);
  ASSERT_EQ(d.wait(3s), 0) << d.log();
  std::vector<std::string> after = notify.until_has("STOPPING=1", 3s);
  ASSERT_TRUE(has(after, "STOPPING=1"));
  for (const std::string& m : notify.drain(200ms)) after.push_back(m);
  const auto stopping = std::find_if(after.begin(), after.end(),
                                     [](const std::string& m) { return m.find("STOPPING=1") != std::string::npos; });
  EXPECT_FALSE(std::any_of(stopping, after.end(),
                           [](const std::string& m) { return m.find("READY=1") != std::string::npos; }));
}

}  // namespace
}  // namespace rimu::test
