// The watchdog interval from the environment values, and the data-flow gate.
#include "daemon/service/watchdog.hpp"

#include <gtest/gtest.h>

namespace rimu::service {
namespace {

using namespace std::chrono_literals;

TEST(WatchdogInterval, FromUsecAndPid) {
  EXPECT_EQ(watchdog_interval("10000000", std::nullopt, 42), std::chrono::microseconds(10'000'000));
  EXPECT_EQ(watchdog_interval("10000000", "42", 42), std::chrono::microseconds(10'000'000));
  EXPECT_FALSE(watchdog_interval("10000000", "43", 42).has_value());  // for another process
  EXPECT_FALSE(watchdog_interval(std::nullopt, "42", 42).has_value());
  EXPECT_FALSE(watchdog_interval("0", std::nullopt, 42).has_value());
  EXPECT_FALSE(watchdog_interval("10s", std::nullopt, 42).has_value());
  EXPECT_FALSE(watchdog_interval("", std::nullopt, 42).has_value());
  EXPECT_FALSE(watchdog_interval("-5", std::nullopt, 42).has_value());
}

TEST(WatchdogGate, PingsAtHalfTheIntervalOnlyWhileDataFlows) {
  WatchdogGate gate(10s);
  EXPECT_EQ(gate.poll_period(), 2500ms);
  const WatchdogGate::Clock::time_point t0{};
  EXPECT_FALSE(gate.should_ping(t0 + 1s));  // no data yet
  gate.data_seen(t0 + 1s);
  EXPECT_TRUE(gate.should_ping(t0 + 1s));
  gate.data_seen(t0 + 2s);
  EXPECT_FALSE(gate.should_ping(t0 + 3s));  // too soon after the last ping
  EXPECT_TRUE(gate.should_ping(t0 + 6s));
  // Data stops: no more pings, so systemd's watchdog restarts the daemon.
  EXPECT_FALSE(gate.should_ping(t0 + 12s));
  EXPECT_FALSE(gate.should_ping(t0 + 20s));
  gate.data_seen(t0 + 21s);
  EXPECT_TRUE(gate.should_ping(t0 + 21s));
}

}  // namespace
}  // namespace rimu::service
