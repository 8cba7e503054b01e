// The modem-line reed source. Pseudo-terminals have no modem-status interrupts
// (TIOCMIWAIT and TIOCMGET give ENOTTY on a pty), so the real-port test checks the clear
// error; the thread and edge logic run against a scripted port whose wait blocks in a
// real read() — and is interrupted by the source's real stop signal.
#include "drivers/reed/modem_edge_detector.hpp"
#include "drivers/reed/modem_line.hpp"
#include "drivers/reed/modem_port.hpp"
#include "drivers/reed/modem_reed_source.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace rimu::reed {
namespace {

TEST(ModemLine, ParsesNamesAndMapsToTiocmBits) {
  EXPECT_EQ(parse_modem_line("CTS"), ModemLine::cts);
  EXPECT_EQ(parse_modem_line("dsr"), ModemLine::dsr);
  EXPECT_EQ(parse_modem_line("dcd"), ModemLine::dcd);
  EXPECT_EQ(parse_modem_line("cd"), ModemLine::dcd);
  EXPECT_EQ(parse_modem_line("ri"), ModemLine::ri);
  EXPECT_FALSE(parse_modem_line("rts").has_value());  // an output, not a status line
  EXPECT_EQ(modem_line_bit(ModemLine::cts), TIOCM_CTS);
  EXPECT_EQ(modem_line_bit(ModemLine::dsr), TIOCM_DSR);
  EXPECT_EQ(modem_line_bit(ModemLine::dcd), TIOCM_CD);
  EXPECT_EQ(modem_line_bit(ModemLine::ri), TIOCM_RI);
}

TEST(ModemEdgeDetector, EdgesFromLevelChangesWithCounter) {
  ModemEdgeDetector d(false, 0u, false);
  auto e = d.on_wake(true, 100, 1u);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->closed);
  EXPECT_EQ(e->host_ns, 100);
  EXPECT_EQ(e->lost_before, 0u);
  e = d.on_wake(false, 200, 4u);  // three transitions, level changed: two were missed
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->closed);
  EXPECT_EQ(e->lost_before, 2u);
  EXPECT_FALSE(d.on_wake(false, 300, 6u));  // went and came back before we read it
  EXPECT_FALSE(d.on_wake(false, 350, 6u));  // nothing at all: spurious
  e = d.on_wake(true, 400, 7u);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->lost_before, 2u);  // the unseen pair is charged to the next edge
  EXPECT_EQ(d.spurious(), 1u);
  EXPECT_EQ(d.lost(), 4u);
}

TEST(ModemEdgeDetector, WithoutCounterAndInverted) {
  ModemEdgeDetector d(true, std::nullopt, true);  // closed while NOT asserted
  auto e = d.on_wake(false, 10, std::nullopt);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->closed);
  EXPECT_FALSE(d.on_wake(false, 20, std::nullopt));  // woken, same level: two lost
  e = d.on_wake(true, 30, std::nullopt);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->closed);
  EXPECT_EQ(e->lost_before, 2u);
}

/// A port whose status lines the test sets; wait_change() blocks in read() on a pipe
/// until the test "toggles" the line (or a signal interrupts it).
class ScriptedPort : public ModemPort {
 public:
  ScriptedPort() {
    if (::pipe2(fds_, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  }
  ~ScriptedPort() override {
    ::close(fds_[0]);
    ::close(fds_[1]);
  }
  /// Sets the level (and counter) and wakes the waiter.
  void change(bool asserted, std::uint32_t count) {
    bits_ = asserted ? TIOCM_CD : 0;
    count_ = count;
    const char c = 'x';
    [[maybe_unused]] const ssize_t n = ::write(fds_[1], &c, 1);
  }
  int wait_change(int mask) override {
    last_mask = mask;
    ++waits;
    char c;
    const ssize_t n = ::read(fds_[0], &c, 1);
    return n == 1 ? 0 : errno;
  }
  int get_lines(int& bits) override {
    bits = bits_.load();
    return 0;
  }
  std::optional<std::uint32_t> transitions(ModemLine) override { return count_.load(); }
  std::string name() const override { return "scripted"; }
  std::atomic<int> last_mask{0};
  std::atomic<int> waits{0};  ///< how often the source entered wait_change
  /// Spins (bounded) until the source has entered its `n`th wait: its earlier reads are done.
  bool await_waits(int n) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (waits.load() < n && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return waits.load() >= n;
  }

 private:
  int fds_[2]{-1, -1};
  std::atomic<int> bits_{0};
  std::atomic<std::uint32_t> count_{0};
};

struct EdgeLog {
  std::mutex m;
  std::condition_variable cv;
  std::vector<HostEdge> edges;
  std::string error;
  ReedCallbacks callbacks() {
    ReedCallbacks cb;
    cb.on_edge = [this](const HostEdge& e) {
      std::lock_guard lock(m);
      edges.push_back(e);
      cv.notify_all();
    };
    cb.on_error = [this](const std::string& r) {
      std::lock_guard lock(m);
      error = r;
      cv.notify_all();
    };
    return cb;
  }
  bool wait_for_edges(std::size_t n) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return edges.size() >= n; });
  }
  bool wait_for_error() {
    std::unique_lock lock(m);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return !error.empty(); });
  }
};

TEST(ModemReedSource, EdgesFromAScriptedPortOnItsThreadAndAStopThatInterruptsTheWait) {
  auto port = std::make_unique<ScriptedPort>();
  ScriptedPort& p = *port;
  EdgeLog log;
  std::atomic<std::int64_t> fake_now{1'000};
  ModemReedSource source(std::move(port), ModemLine::dcd, false, log.callbacks(),
                         [&] { return fake_now.fetch_add(1'000); });
  ASSERT_TRUE(p.await_waits(1));  // the initial level is read: now toggle
  p.change(true, 1);
  ASSERT_TRUE(log.wait_for_edges(1));
  ASSERT_TRUE(p.await_waits(2));
  p.change(false, 4);  // two transitions missed
  ASSERT_TRUE(log.wait_for_edges(2));
  ASSERT_TRUE(p.await_waits(3));
  EXPECT_EQ(p.last_mask.load(), TIOCM_CD);
  // The thread now blocks in read(); stop() must get it out with its signal.
  source.stop();
  EXPECT_FALSE(source.running());
  ASSERT_EQ(log.edges.size(), 2u);
  EXPECT_TRUE(log.edges[0].closed);
  EXPECT_EQ(log.edges[0].host_ns, 1'000);
  EXPECT_FALSE(log.edges[1].closed);
  EXPECT_EQ(log.edges[1].host_ns, 2'000);
  EXPECT_EQ(log.edges[1].lost_before, 2u);
  EXPECT_TRUE(log.error.empty());
}

TEST(ModemReedSource, OnAPseudoTerminalItSaysTheLineCannotBeWatched) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  char name[128];
  ASSERT_EQ(::ptsname_r(master, name, sizeof name), 0);
  EdgeLog log;
  ModemOptions o;
  o.path = name;
  o.line = ModemLine::cts;
  ModemReedSource source(o, log.callbacks());
  ASSERT_TRUE(log.wait_for_error());
  // Linux ptys answer both TIOCMGET and TIOCMIWAIT with ENOTTY; whichever comes first.
  EXPECT_NE(log.error.find(std::string(name)), std::string::npos) << log.error;
  EXPECT_NE(log.error.find("Inappropriate ioctl"), std::string::npos) << log.error;
  EXPECT_TRUE(log.error.find("no modem status lines") != std::string::npos ||
              log.error.find("no modem-status interrupts") != std::string::npos)
      << log.error;
  source.stop();
  ::close(master);
}

TEST(ModemReedSource, MissingPortThrowsWithWhatToCheck) {
  ModemOptions o;
  o.path = "/dev/ttyS-rimu-missing";
  try {
    ModemReedSource source(o, ReedCallbacks{});
    FAIL();
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    EXPECT_NE(std::string(e.what()).find("cannot open modem-line port /dev/ttyS-rimu-missing"), std::string::npos);
  }
}

}  // namespace
}  // namespace rimu::reed
