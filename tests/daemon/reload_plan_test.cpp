// What a SIGHUP applies and what it reports as needing a restart; a bad live value
// applies nothing.
#include <gtest/gtest.h>

#include <algorithm>

#include "daemon/reload_plan.hpp"

namespace rimu {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(ReloadPlan, NothingChanged) {
  const config::DaemonConfig c;
  const ReloadPlan p = *plan_reload(c, c);
  EXPECT_TRUE(p.applied.empty());
  EXPECT_TRUE(p.restart_needed.empty());
  EXPECT_FALSE(p.log_level_changed);
}

TEST(ReloadPlan, LiveSettingsApplyOthersNeedARestart) {
  const config::DaemonConfig running;
  config::DaemonConfig next;
  next.publish.destinations = {"127.0.0.1:9999", "127.0.0.1:9998"};
  next.publish.allow = {"10.0.0.0/8"};
  next.publish.status_period_s = 2.0;
  next.publish.max_subscribers = 4;
  next.publish.max_leases_per_host = 2;
  next.publish.host_request_rate_per_s = 50;
  next.log.level = "debug";
  next.rm.mode = RmMode::paper;
  next.device.link.tcp.port = 1234;
  next.publish.control = "127.0.0.1:1";
  const Expected<ReloadPlan> planned = plan_reload(running, next);
  ASSERT_TRUE(planned) << planned.error().text();
  const ReloadPlan& p = *planned;
  for (const char* s : {"/publish/destinations", "/publish/allow", "/publish/status_period_s",
                        "/publish/max_subscribers", "/publish/max_leases_per_host",
                        "/publish/host_request_rate_per_s", "/log/level"})
    EXPECT_TRUE(contains(p.applied, s)) << s << ": " << join_pointers(p.applied);
  for (const char* s : {"/rm/mode", "/device/tcp/port", "/publish/control"})
    EXPECT_TRUE(contains(p.restart_needed, s)) << s << ": " << join_pointers(p.restart_needed);
  // The restart-only settings keep their running values; the live ones take the new.
  EXPECT_EQ(p.next_running.rm.mode, RmMode::increment);
  EXPECT_EQ(p.next_running.device.link.tcp.port, running.device.link.tcp.port);
  EXPECT_EQ(p.next_running.publish.control, running.publish.control);
  EXPECT_EQ(p.next_running.publish.destinations.size(), 2u);
  EXPECT_EQ(p.next_running.log.level, "debug");
  EXPECT_TRUE(p.log_level_changed);
  EXPECT_EQ(p.publish.destinations.size(), 2u);
  EXPECT_EQ(p.publish.max_subscribers, 4u);
  EXPECT_EQ(p.publish.max_leases_per_host, 2u);
  EXPECT_EQ(p.publish.host_request_rate_per_s, 50.0);
  // Compared against the new running config, the restart-only changes are still reported.
  const ReloadPlan again = *plan_reload(p.next_running, next);
  EXPECT_TRUE(again.applied.empty()) << join_pointers(again.applied);
  EXPECT_TRUE(contains(again.restart_needed, "/rm/mode"));
}

TEST(ReloadPlan, ABadLiveValueAppliesNothing) {
  const config::DaemonConfig running;
  config::DaemonConfig next;
  next.publish.allow = {"127.0.0.0/8", "not-a-prefix"};
  const Expected<ReloadPlan> allow = plan_reload(running, next);
  ASSERT_FALSE(allow);
  EXPECT_EQ(allow.error().kind, ErrorKind::invalid);
  EXPECT_EQ(allow.error().pointer, "/publish/allow/1");
  next.publish.allow = running.publish.allow;
  next.publish.destinations = {"no-port-here"};
  const Expected<ReloadPlan> dest = plan_reload(running, next);
  ASSERT_FALSE(dest);
  EXPECT_EQ(dest.error().pointer, "/publish/destinations/0");
  EXPECT_EQ(dest.error().text(), "/publish/destinations/0: \"no-port-here\": expected HOST:PORT");
}

TEST(ReloadPlan, JoinPointers) {
  EXPECT_EQ(join_pointers({}), "none");
  EXPECT_EQ(join_pointers({"/a", "/b"}), "/a, /b");
}

}  // namespace
}  // namespace rimu
