// The /metrics page from a `status` message: every status counter a metric, names and
// families by the text format's rules, label values escaped, unknowns left out, states as
// labelled gauges with exactly one series at 1.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/message_format.hpp"
#include "daemon/metrics/metrics_text.hpp"
#include "daemon/metrics/rate_meter.hpp"

namespace rimu::metrics {
namespace {

/// A live status with every optional field present.
StatusFacts mt_full_facts() {
  StatusFacts f;
  f.t = 42.25;
  f.link_up = true;
  f.since_sample_s = 0.01;
  RmStatus& r = f.rm;
  r.state = RmState::rotating;
  r.rev = 17;
  r.period_s = 2.0;
  r.rate_rad_s = -3.14;
  r.bias_valid = true;
  r.acc_bias = {0.01, -0.02};
  r.gyr_bias = {1e-4, -2e-4};
  r.axial_bias_valid = true;
  r.axial_bias = 3e-5;
  r.axial_scale_valid = true;
  r.axial_scale = 0.001;
  r.axial_acc_state = GravityFitState::estimated;
  r.axial_acc = 0.0235;
  r.axial_acc_s = 60.0;
  r.in_plane_scale_state = GravityFitState::estimated;
  r.in_plane_scale = -0.0005;
  r.in_plane_scale_s = 30.0;
  r.g_sensitivity_state = GSensitivityState::estimated;
  r.g_sensitivity = Eigen::Vector2d(1e-6, -2e-6);
  r.g_sensitivity_a_known = true;
  r.g_sensitivity_s = 120.0;
  r.magnets = 4;
  r.magnet_angles = {0.0, 1.57, 3.14, 4.71};
  r.vehicle = VehicleState::standing;
  r.rm_good = true;
  r.rm_quality_reason = RmCause::none;
  r.coupling_valid = true;
  r.gyr_coupling = {0.002, -0.001};
  r.coupling_revs = 8;
  r.coupling_source = RmCause::from_ripple;
  r.calibration_loaded = true;
  r.axial_bias_updates = 3;
  r.motion_ratio = 1.5;
  r.profile_valid = true;
  r.profile_revs = 6;
  r.platform_misfit_rad = 0.01;
  r.counters.samples = 4200;
  r.counters.outputs = 4100;
  f.frames.frames = 4300;
  f.frames.bad_checksum = 2;
  f.host_edges = 5;
  f.pipeline.subscribers = 3;
  f.pipeline.published = 9000;
  f.link.transport = "tcp:127.0.0.1:4001";
  f.link.connected = true;
  f.link.device_id = "037003F8";
  f.link.product_code = "MTi-1";
  f.link.firmware = "1.12.0";
  ServiceFacts& s = f.service.emplace();
  s.host_time = 1.7e9;
  s.requests = 11;
  s.imu_messages = 4100;
  return f;
}

std::string mt_page(const StatusFacts& f, const PageExtras& x = {}) { return metrics_text(status_message(f), x); }

struct Family {
  std::string type;
  bool help = false;
};

/// The page's families (from HELP/TYPE) and sample lines (name → "labels value" lines).
struct ParsedPage {
  std::map<std::string, Family> families;
  std::vector<std::string> family_order;
  std::multimap<std::string, std::string> samples;  // name → rest of the line
  std::vector<std::string> errors;
};

ParsedPage mt_parse(const std::string& text) {
  ParsedPage p;
  static const std::regex name_re("[a-zA-Z_:][a-zA-Z0-9_:]*");
  static const std::regex sample_re(R"(([a-zA-Z_:][a-zA-Z0-9_:]*)(\{(.*)\})? (\S+))");
  static const std::regex label_re(R"(([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)\"(,|$))");
  std::istringstream in(text);
  std::string line;
  std::set<std::string> series;
  std::string current;
  while (std::getline(in, line)) {
    if (line.rfind("# HELP ", 0) == 0) {
      const std::string name = line.substr(7, line.find(' ', 7) - 7);
      if (!std::regex_match(name, name_re)) p.errors.push_back("bad name in HELP: " + line);
      if (p.families[name].help) p.errors.push_back("second HELP: " + line);
      p.families[name].help = true;
      current = name;
      p.family_order.push_back(name);
      continue;
    }
    if (line.rfind("# TYPE ", 0) == 0) {
      const std::size_t sp = line.find(' ', 7);
      const std::string name = line.substr(7, sp - 7);
      if (name != current) p.errors.push_back("TYPE not after its HELP: " + line);
      p.families[name].type = line.substr(sp + 1);
      continue;
    }
    std::smatch m;
    if (!std::regex_match(line, m, sample_re)) {
      p.errors.push_back("not a sample line: " + line);
      continue;
    }
    const std::string name = m[1];
    if (name != current) p.errors.push_back("sample outside its family: " + line);
    std::string labels = m[3];
    std::string rest = labels;
    while (!rest.empty()) {
      std::smatch lm;
      if (!std::regex_search(rest, lm, label_re) || lm.position(0) != 0) {
        p.errors.push_back("bad labels: " + line);
        break;
      }
      rest = lm.suffix();
    }
    if (!series.insert(name + "{" + labels + "}").second) p.errors.push_back("duplicate series: " + line);
    const std::string value = m[4];
    if (value != "NaN" && value != "+Inf" && value != "-Inf") {
      char* end = nullptr;
      (void)std::strtod(value.c_str(), &end);
      if (*end != '\0') p.errors.push_back("bad value: " + line);
    }
    p.samples.emplace(name, (labels.empty() ? "" : "{" + labels + "} ") + value);
  }
  return p;
}

std::string mt_value(const ParsedPage& p, const std::string& name, const std::string& labels = "") {
  const auto [b, e] = p.samples.equal_range(name);
  for (auto it = b; it != e; ++it) {
    const std::string& s = it->second;
    if (labels.empty() && s.find('{') == std::string::npos) return s;
    if (!labels.empty() && s.rfind("{" + labels + "} ", 0) == 0) return s.substr(labels.size() + 3);
  }
  return "<absent>";
}

TEST(MetricsText, EveryStatusCounterIsAMetric) {
  const StatusFacts f = mt_full_facts();
  const nlohmann::json st = status_message(f);
  const ParsedPage p = mt_parse(metrics_text(st, {}));
  ASSERT_TRUE(p.errors.empty()) << p.errors.front();
  ASSERT_GT(st["counters"].size(), 30u);
  for (const auto& [key, v] : st["counters"].items()) {
    const std::string name = counter_metric_name(key);
    ASSERT_TRUE(p.families.count(name)) << key;
    EXPECT_EQ(p.families.at(name).type, key == "subscribers" ? "gauge" : "counter") << key;
    EXPECT_EQ(mt_value(p, name), std::to_string(v.get<std::uint64_t>())) << key;
  }
  EXPECT_EQ(mt_value(p, "rimu_frames_total"), "4300");
  EXPECT_EQ(mt_value(p, "rimu_samples_total"), "4200");
  EXPECT_EQ(mt_value(p, "rimu_host_edges_total"), "5");
  EXPECT_EQ(mt_value(p, "rimu_subscribers"), "3");
}

TEST(MetricsText, NamesFollowTheConventions) {
  PageExtras x;
  x.published_rate = 120.5;
  const ParsedPage p = mt_parse(mt_page(mt_full_facts(), x));
  ASSERT_TRUE(p.errors.empty()) << p.errors.front();
  const std::set<std::string> types = {"counter", "gauge"};
  for (const auto& [name, fam] : p.families) {
    EXPECT_EQ(name.rfind("rimu_", 0), 0u) << name;
    EXPECT_TRUE(fam.help) << name;
    EXPECT_TRUE(types.count(fam.type)) << name << ": " << fam.type;
    const bool total = name.size() > 6 && name.compare(name.size() - 6, 6, "_total") == 0;
    EXPECT_EQ(total, fam.type == "counter") << name;  // counters end in _total, nothing else does
    for (const char* not_base : {"_deg", "_degrees", "_ms", "_milliseconds", "_percent", "_mm"})
      EXPECT_EQ(name.find(not_base), std::string::npos) << name;
  }
  // Families are unique and every one of them has its samples below it.
  EXPECT_EQ(std::set<std::string>(p.family_order.begin(), p.family_order.end()).size(), p.family_order.size());
}

TEST(MetricsText, TheIssuesMetricsArePresent) {
  PageExtras x;
  x.start_time_s = 1.7e9;
  x.uptime_s = 12.5;
  x.published_rate = 120.5;
  const ParsedPage p = mt_parse(mt_page(mt_full_facts(), x));
  ASSERT_TRUE(p.errors.empty()) << p.errors.front();
  EXPECT_EQ(mt_value(p, "rimu_link_up"), "1");
  EXPECT_EQ(mt_value(p, "rimu_device_info", R"(device_id="037003F8",product_code="MTi-1",firmware="1.12.0")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_link_info", R"(transport="tcp:127.0.0.1:4001")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_build_info", std::string("version=\"") + RIMU_VERSION + "\""), "1");
  EXPECT_EQ(mt_value(p, "rimu_uptime_seconds"), "12.5");
  EXPECT_EQ(mt_value(p, "rimu_start_time_seconds"), "1700000000");
  EXPECT_EQ(mt_value(p, "rimu_published_messages_per_second"), "120.5");
  // rm state: one series per state, only the current one 1.
  for (const char* s : {"locked", "spinup", "stalled", "lost", "configuring", "no_data"})
    EXPECT_EQ(mt_value(p, "rimu_rm_state", std::string("state=\"") + s + "\""), "0") << s;
  EXPECT_EQ(mt_value(p, "rimu_rm_state", R"(state="rotating")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality", R"(quality="good")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality", R"(quality="degraded")"), "0");
  for (const char* r : {"not_rotating", "constants_unlearned", "platform_misfit", "strong_motion", "no_standstill"})
    EXPECT_EQ(mt_value(p, "rimu_rm_quality_reason", std::string("reason=\"") + r + "\""), "0") << r;
  EXPECT_EQ(mt_value(p, "rimu_vehicle_state", R"(state="standing")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_vehicle_state", R"(state="moving")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_vehicle_state", R"(state="unknown")"), "0");
  // Bias estimates per axis, learned constants.
  EXPECT_EQ(mt_value(p, "rimu_acc_bias_meters_per_second_squared", R"(axis="x")"), "0.01");
  EXPECT_EQ(mt_value(p, "rimu_acc_bias_meters_per_second_squared", R"(axis="y")"), "-0.02");
  EXPECT_EQ(mt_value(p, "rimu_gyr_bias_radians_per_second", R"(axis="x")"), "0.0001");
  EXPECT_EQ(mt_value(p, "rimu_gyr_bias_radians_per_second", R"(axis="y")"), "-0.0002");
  EXPECT_EQ(mt_value(p, "rimu_axial_bias_radians_per_second"), "3e-05");
  EXPECT_EQ(mt_value(p, "rimu_axial_scale_error_ratio"), "0.001");
  EXPECT_EQ(mt_value(p, "rimu_axial_acc_error_meters_per_second_squared"), "0.0235");
  EXPECT_EQ(mt_value(p, "rimu_axial_acc_state", R"(state="estimated")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_axial_acc_state", R"(state="no_site")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_in_plane_scale_error_ratio"), "-0.0005");
  EXPECT_EQ(mt_value(p, "rimu_in_plane_scale_state", R"(state="estimated")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_in_plane_scale_state", R"(state="unobservable")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_g_sensitivity_state", R"(state="estimated")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_g_sensitivity_state", R"(state="modulated")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_magnet_angle_radians", R"(magnet="2")"), "3.14");
  EXPECT_EQ(mt_value(p, "rimu_gyr_coupling_ratio", R"(axis="y")"), "-0.001");
  EXPECT_EQ(mt_value(p, "rimu_coupling_revolutions"), "8");
  EXPECT_EQ(mt_value(p, "rimu_calibration_loaded"), "1");
  EXPECT_EQ(mt_value(p, "rimu_profile_learned"), "1");
  EXPECT_EQ(mt_value(p, "rimu_profile_revolutions"), "6");
  EXPECT_EQ(mt_value(p, "rimu_axial_bias_updates_total"), "3");
  EXPECT_EQ(mt_value(p, "rimu_vibration_ratio"), "1.5");
  EXPECT_NEAR(std::stod(mt_value(p, "rimu_platform_misfit_radians")), 0.01, 1e-12);  // status says degrees
  EXPECT_EQ(mt_value(p, "rimu_revolutions_total"), "17");
  EXPECT_EQ(mt_value(p, "rimu_revolution_period_seconds"), "2");
  EXPECT_EQ(mt_value(p, "rimu_platform_rate_radians_per_second"), "-3.14");
  EXPECT_EQ(mt_value(p, "rimu_device_time_seconds"), "42.25");
  EXPECT_EQ(mt_value(p, "rimu_host_time_seconds"), "1700000000");
  EXPECT_EQ(mt_value(p, "rimu_metrics_responses_total", R"(code="404")"), "0");
}

TEST(MetricsText, UnknownEstimatesAreLeftOutTheirFamiliesStay) {
  StatusFacts f;  // nothing known yet: no sample, link down
  const ParsedPage p = mt_parse(mt_page(f));
  ASSERT_TRUE(p.errors.empty()) << p.errors.front();
  for (const char* n : {"rimu_acc_bias_meters_per_second_squared", "rimu_gyr_bias_radians_per_second",
                        "rimu_axial_bias_radians_per_second", "rimu_gyr_coupling_ratio", "rimu_revolution_period_seconds",
                        "rimu_device_time_seconds", "rimu_published_messages_per_second", "rimu_platform_misfit_radians"}) {
    EXPECT_EQ(p.samples.count(n), 0u) << n;
    EXPECT_TRUE(p.families.count(n)) << n;
  }
  EXPECT_EQ(mt_value(p, "rimu_link_up"), "0");
  EXPECT_EQ(mt_value(p, "rimu_rm_state", R"(state="no_data")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_state", R"(state="locked")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality", R"(quality="degraded")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality_reason", R"(reason="not_rotating")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_vehicle_state", R"(state="unknown")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_device_info", R"(device_id="",product_code="",firmware="")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_frames_total"), "0");
}

TEST(MetricsText, DegradedShowsItsReason) {
  StatusFacts f = mt_full_facts();
  f.rm.rm_good = false;
  f.rm.rm_quality_reason = RmCause::strong_motion;
  f.rm.vehicle = VehicleState::moving;
  const ParsedPage p = mt_parse(mt_page(f));
  ASSERT_TRUE(p.errors.empty()) << p.errors.front();
  EXPECT_EQ(mt_value(p, "rimu_rm_quality", R"(quality="degraded")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality", R"(quality="good")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality_reason", R"(reason="strong_motion")"), "1");
  EXPECT_EQ(mt_value(p, "rimu_rm_quality_reason", R"(reason="not_rotating")"), "0");
  EXPECT_EQ(mt_value(p, "rimu_vehicle_state", R"(state="moving")"), "1");
}

TEST(MetricsText, LabelValuesAreEscaped) {
  EXPECT_EQ(escape_label_value(R"(plain)"), "plain");
  EXPECT_EQ(escape_label_value("a\"b\\c\nd"), R"(a\"b\\c\nd)");
  StatusFacts f = mt_full_facts();
  f.link.transport = "serial:/dev/tty\"odd\\\nname";
  f.link.device_id = "x\"y";
  const std::string text = mt_page(f);
  EXPECT_NE(text.find(R"(rimu_link_info{transport="serial:/dev/tty\"odd\\\nname"} 1)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(device_id="x\"y")"), std::string::npos);
  const ParsedPage p = mt_parse(text);
  EXPECT_TRUE(p.errors.empty()) << p.errors.front();
}

TEST(MetricsText, LargeCountersStayExact) {
  StatusFacts f = mt_full_facts();
  f.frames.frames = std::numeric_limits<std::uint64_t>::max();
  const ParsedPage p = mt_parse(mt_page(f));
  EXPECT_EQ(mt_value(p, "rimu_frames_total"), "18446744073709551615");
}

TEST(MetricsText, AStatusOfTheWrongShapeNeverThrows) {
  for (const char* doc : {R"(null)", R"([])", R"({"state":5,"counters":"many","bias":{"acc":[1]},"link":[]})",
                          R"({"counters":{"frames":"x","samples":-3},"magnets":{"a":1},"installation":7})"}) {
    std::string text;
    ASSERT_NO_THROW(text = metrics_text(nlohmann::json::parse(doc), {})) << doc;
    const ParsedPage p = mt_parse(text);
    EXPECT_TRUE(p.errors.empty()) << doc << ": " << p.errors.front();
    EXPECT_EQ(p.samples.count("rimu_build_info"), 1u) << doc;
  }
}

TEST(MetricsText, TheGrafanaDashboardUsesOnlyTheseMetrics) {
  std::ifstream f(std::string(RIMU_SOURCE_DIR) + "/packaging/grafana/rimu-dashboard.json");
  ASSERT_TRUE(f) << "packaging/grafana/rimu-dashboard.json";
  const nlohmann::json dash = nlohmann::json::parse(f);
  PageExtras x;
  x.published_rate = 1.0;
  const ParsedPage p = mt_parse(mt_page(mt_full_facts(), x));
  static const std::regex metric_re("rimu_[a-z0-9_]+");
  std::size_t exprs = 0;
  for (const nlohmann::json& panel : dash.at("panels")) {
    if (!panel.contains("targets")) continue;
    for (const nlohmann::json& t : panel["targets"]) {
      const std::string e = t.at("expr");
      ++exprs;
      for (auto it = std::sregex_iterator(e.begin(), e.end(), metric_re); it != std::sregex_iterator(); ++it)
        EXPECT_TRUE(p.families.count(it->str())) << it->str() << " in " << e;
    }
  }
  EXPECT_GT(exprs, 20u);
}

TEST(RateMeter, RateOverSnapshotsAtLeastTheIntervalApart) {
  RateMeter m(1.0);
  EXPECT_FALSE(m.rate());
  m.add(10.0, 100);
  EXPECT_FALSE(m.rate());
  m.add(10.5, 150);  // too close to the base: waits
  EXPECT_FALSE(m.rate());
  m.add(12.0, 400);
  ASSERT_TRUE(m.rate());
  EXPECT_DOUBLE_EQ(*m.rate(), 150.0);
  m.add(12.2, 500);  // kept: the last rate stays
  EXPECT_DOUBLE_EQ(*m.rate(), 150.0);
  m.add(13.0, 500);
  EXPECT_DOUBLE_EQ(*m.rate(), 100.0);
  m.add(14.0, 10);  // went down: starts over
  EXPECT_FALSE(m.rate());
  m.add(16.0, 30);
  EXPECT_DOUBLE_EQ(*m.rate(), 10.0);
}

}  // namespace
}  // namespace rimu::metrics
