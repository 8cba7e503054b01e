// publish.metrics in the config: off by default, checked like the other addresses (the JSON
// pointer named), in the effective config, and a change needs a restart.
#include <gtest/gtest.h>

#include <algorithm>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "daemon/reload_plan.hpp"

namespace rimu {
namespace {

config::DaemonConfig mc_load(const char* text) { return config::load_daemon_config(nlohmann::json::parse(text)); }

TEST(MetricsConfig, OffByDefaultAndRead) {
  EXPECT_EQ(config::DaemonConfig{}.publish.metrics, "");
  EXPECT_EQ(config::daemon_config_to_json(config::DaemonConfig{})["publish"]["metrics"], "");
  const config::DaemonConfig c = mc_load(R"({"publish":{"metrics":"127.0.0.1:9464"}})");
  EXPECT_EQ(c.publish.metrics, "127.0.0.1:9464");
  EXPECT_EQ(config::daemon_config_to_json(c)["publish"]["metrics"], "127.0.0.1:9464");
  EXPECT_EQ(mc_load(R"({"publish":{"metrics":"[::1]:9464"}})").publish.metrics, "[::1]:9464");
}

TEST(MetricsConfig, BadValuesNameTheKey) {
  for (const auto& [doc, why] : std::vector<std::pair<const char*, const char*>>{
           {R"({"publish":{"metrics":9464}})", "expected string"},
           {R"({"publish":{"metrics":"9464"}})", "HOST:PORT"},
           {R"({"publish":{"metrics":"127.0.0.1:0"}})", "1-65535"},
           {R"({"publish":{"metrics":"300.0.0.1:9464"}})", "not an IPv4 address"},
           {R"({"publish":{"metrics":"[host]:9464"}})", "not an IP address"}}) {
    try {
      (void)mc_load(doc);
      ADD_FAILURE() << doc;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.pointer, "/publish/metrics") << doc << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << doc << ": " << e.what();
    }
  }
}

TEST(MetricsConfig, AChangeNeedsARestart) {
  const config::DaemonConfig running;
  config::DaemonConfig next;
  next.publish.metrics = "127.0.0.1:9464";
  const ReloadPlan p = *plan_reload(running, next);
  EXPECT_NE(std::find(p.restart_needed.begin(), p.restart_needed.end(), "/publish/metrics"), p.restart_needed.end());
  EXPECT_EQ(std::find(p.applied.begin(), p.applied.end(), "/publish/metrics"), p.applied.end());
  EXPECT_EQ(p.next_running.publish.metrics, "");
}

}  // namespace
}  // namespace rimu
