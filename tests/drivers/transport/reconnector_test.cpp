// The Reconnector over real links: a pseudo-terminal that vanishes and comes back at the
// same (symlinked) path, bounded retries, and the hotplug "try now".
#include "drivers/transport/reconnector.hpp"
#include "drivers/transport/serial_transport.hpp"
#include "tests/drivers/transport/test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace rimu::transport {
namespace {

using std::chrono::milliseconds;

/// Everything the callbacks report, in order.
struct Recorder {
  int ups = 0;
  std::vector<std::string> downs;
  struct Retry {
    std::uint32_t attempt;
    milliseconds delay;
    std::string reason;
  };
  std::vector<Retry> retries;
  std::vector<std::string> give_ups;
  std::string data;

  LinkCallbacks callbacks(bool read) {
    LinkCallbacks cb;
    cb.on_up = [this](Transport&) { ++ups; };
    cb.on_down = [this](const std::string& r) { downs.push_back(r); };
    cb.on_retry = [this](std::uint32_t a, milliseconds d, const std::string& r) { retries.push_back({a, d, r}); };
    cb.on_give_up = [this](const std::string& r) { give_ups.push_back(r); };
    if (read) {
      cb.on_data = [this](std::span<const std::byte> bytes) {
        data.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      };
    }
    return cb;
  }
};

ReconnectOptions fast_schedule() {
  ReconnectOptions o;
  o.backoff.initial = milliseconds(5);
  o.backoff.max = milliseconds(40);
  return o;
}

TEST(Reconnector, VanishedPtyGoesDownRetriesOnScheduleAndComesBackAtTheSamePath) {
  test::TempDir dir;
  const std::filesystem::path link = dir.path() / "rimu-mti0";
  auto pty = std::make_unique<test::Pty>();
  std::filesystem::create_symlink(pty->slave(), link);

  boost::asio::io_context io;
  SerialOptions so;
  so.path = link.string();
  Recorder rec;
  Reconnector reconnector(io, std::make_unique<SerialOpener>(io, so), fast_schedule(), rec.callbacks(true));
  EXPECT_EQ(reconnector.description(), "serial:" + link.string() + "@115200");
  reconnector.start();
  ASSERT_TRUE(test::run_until(io, [&] { return rec.ups == 1; }));
  EXPECT_EQ(reconnector.state(), LinkState::up);
  ASSERT_NE(reconnector.transport(), nullptr);
  pty->write("first");
  ASSERT_TRUE(test::run_until(io, [&] { return rec.data == "first"; }));

  // The device vanishes: its tty hangs up and its node (here: the symlink) goes away.
  pty->close_master();
  std::filesystem::remove(link);
  ASSERT_TRUE(test::run_until(io, [&] { return rec.downs.size() == 1; }));
  EXPECT_NE(rec.downs[0].find("serial:" + link.string() + "@115200: read failed"), std::string::npos) << rec.downs[0];
  EXPECT_NE(rec.downs[0].find("unplugged"), std::string::npos) << rec.downs[0];
  EXPECT_EQ(reconnector.transport(), nullptr);

  // Reopening fails while the path is missing, on the backoff schedule.
  ASSERT_TRUE(test::run_until(io, [&] { return rec.retries.size() >= 5; }));
  for (std::size_t i = 0; i < rec.retries.size(); ++i) {
    EXPECT_EQ(rec.retries[i].attempt, i + 1);
    EXPECT_EQ(rec.retries[i].delay, backoff_delay(fast_schedule().backoff, static_cast<std::uint32_t>(i)));
    EXPECT_NE(rec.retries[i].reason.find("No such file or directory \u2014 is the device plugged in"),
              std::string::npos)
        << rec.retries[i].reason;
  }
  EXPECT_EQ(rec.retries[4].delay, milliseconds(40));  // capped

  // It re-appears (re-enumerated under another tty name, same stable symlink).
  pty = std::make_unique<test::Pty>();
  std::filesystem::create_symlink(pty->slave(), link);
  ASSERT_TRUE(test::run_until(io, [&] { return rec.ups == 2; }));
  EXPECT_EQ(reconnector.failures(), 0u);
  pty->write("second");
  ASSERT_TRUE(test::run_until(io, [&] { return rec.data == "firstsecond"; }));
  EXPECT_TRUE(rec.give_ups.empty());
  reconnector.stop();
  EXPECT_EQ(reconnector.state(), LinkState::stopped);
}

TEST(Reconnector, BoundedRetriesGiveUpWithTheReason) {
  boost::asio::io_context io;
  SerialOptions so;
  so.path = "/dev/ttyUSB-rimu-missing";
  ReconnectOptions ro = fast_schedule();
  ro.backoff.max_retries = 2;
  Recorder rec;
  Reconnector reconnector(io, std::make_unique<SerialOpener>(io, so), ro, rec.callbacks(false));
  reconnector.start();
  ASSERT_TRUE(test::run_until(io, [&] { return !rec.give_ups.empty(); }));
  EXPECT_EQ(rec.retries.size(), 2u);  // attempts 1 and 2 were retried, attempt 3 gave up
  EXPECT_EQ(reconnector.state(), LinkState::gave_up);
  EXPECT_EQ(reconnector.failures(), 3u);
  EXPECT_NE(rec.give_ups[0].find("cannot open /dev/ttyUSB-rimu-missing"), std::string::npos);
}

TEST(Reconnector, ReconnectNowSkipsTheBackoff) {
  test::TempDir dir;
  const std::filesystem::path link = dir.path() / "tty";
  boost::asio::io_context io;
  SerialOptions so;
  so.path = link.string();
  ReconnectOptions ro;
  ro.backoff.initial = std::chrono::hours(1);  // a retry would never come within the test
  ro.backoff.max = std::chrono::hours(1);
  Recorder rec;
  Reconnector reconnector(io, std::make_unique<SerialOpener>(io, so), ro, rec.callbacks(false));
  reconnector.start();
  ASSERT_TRUE(test::run_until(io, [&] { return rec.retries.size() == 1; }));
  EXPECT_EQ(reconnector.state(), LinkState::waiting);
  test::Pty pty;
  std::filesystem::create_symlink(pty.slave(), link);
  reconnector.reconnect_now();  // what a USB arrival does (callable from the hotplug thread)
  ASSERT_TRUE(test::run_until(io, [&] { return rec.ups == 1; }));
}

TEST(Reconnector, OwnerReportedFailureTakesTheLinkDown) {
  test::Pty pty;
  boost::asio::io_context io;
  SerialOptions so;
  so.path = pty.slave();
  Recorder rec;
  Reconnector reconnector(io, std::make_unique<SerialOpener>(io, so), fast_schedule(), rec.callbacks(false));
  reconnector.start();
  ASSERT_TRUE(test::run_until(io, [&] { return rec.ups == 1; }));
  reconnector.link_failed("no MTData2 for 2 s \u2014 is the device in measurement mode?");
  ASSERT_TRUE(test::run_until(io, [&] { return rec.downs.size() == 1 && rec.ups == 2; }));
  EXPECT_EQ(rec.downs[0], "no MTData2 for 2 s \u2014 is the device in measurement mode?");
  EXPECT_EQ(reconnector.last_reason(), rec.downs[0]);
}

TEST(Reconnector, DestroyedWhileWaitingRunsNoCallback) {
  boost::asio::io_context io;
  SerialOptions so;
  so.path = "/dev/ttyUSB-rimu-missing";
  Recorder rec;
  {
    Reconnector reconnector(io, std::make_unique<SerialOpener>(io, so), fast_schedule(), rec.callbacks(false));
    reconnector.start();
    ASSERT_TRUE(test::run_until(io, [&] { return rec.retries.size() == 1; }));
  }
  const std::size_t seen = rec.retries.size();
  io.restart();
  io.run_for(milliseconds(100));
  EXPECT_EQ(rec.retries.size(), seen);
}

}  // namespace
}  // namespace rimu::transport
