#include "daemon/reload_plan.hpp"

#include <algorithm>

namespace rimu {

std::string join_pointers(const std::vector<std::string>& pointers) {
  if (pointers.empty()) return "none";
  std::string s;
  for (const std::string& p : pointers) s += (s.empty() ? "" : ", ") + p;
  return s;
}

namespace {

/// "/publish/allow/0" → "/publish/allow": report the setting, not the array element.
std::string setting_of(const std::string& path) {
  static const char* const arrays[] = {"/publish/allow", "/publish/destinations", "/publish/destination_streams",
                                       "/realtime/cpus"};
  for (const char* a : arrays) {
    const std::string prefix(a);
    if (path.rfind(prefix + "/", 0) == 0) return prefix;
  }
  return path;
}

void add_unique(std::vector<std::string>& v, const std::string& s) {
  if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
}

}  // namespace

Expected<ReloadPlan> plan_reload(const config::DaemonConfig& running, const config::DaemonConfig& next) {
  ReloadPlan plan;
  for (const std::string& p : config::restart_required_changes(running, next)) add_unique(plan.restart_needed, setting_of(p));
  const nlohmann::json diff = nlohmann::json::diff(config::daemon_config_to_json(running), config::daemon_config_to_json(next));
  for (const nlohmann::json& op : diff) {
    const std::string s = setting_of(op.value("path", ""));
    if (std::find(plan.restart_needed.begin(), plan.restart_needed.end(), s) == plan.restart_needed.end())
      add_unique(plan.applied, s);
  }
  plan.next_running = running;
  config::PublishOptions& p = plan.next_running.publish;
  p.allow = next.publish.allow;
  p.destinations = next.publish.destinations;
  p.destination_streams = next.publish.destination_streams;
  p.status_period_s = next.publish.status_period_s;
  p.max_subscribers = next.publish.max_subscribers;
  p.error_rate_per_s = next.publish.error_rate_per_s;
  p.max_leases_per_host = next.publish.max_leases_per_host;
  p.host_request_rate_per_s = next.publish.host_request_rate_per_s;
  plan.log_level_changed = running.log.level != next.log.level;
  plan.next_running.log.level = next.log.level;
  Expected<publish::PublishSettings> settings = publish::PublishSettings::from_options(p);
  if (!settings) return settings.error();  // nothing applied
  plan.publish = std::move(*settings);
  return plan;
}

}  // namespace rimu
