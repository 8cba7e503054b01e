// The one `status` builder (status_message) and the output stage that gathers its facts
// (OutputStage with a MessageSink): what replay writes and what the live daemon adds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "daemon/jsonl_sink.hpp"
#include "daemon/message_format.hpp"
#include "daemon/pipeline/output_stage.hpp"
#include "tests/daemon/pipeline_test_support.hpp"

namespace rimu {
namespace {

StatusFacts rotating() {
  StatusFacts f;
  f.t = 12.5;
  f.rm.state = RmState::rotating;
  f.rm.counters.samples = 1250;
  f.link_up = true;
  f.since_sample_s = 0.0;
  f.frames.frames = 1300;
  f.stream.lost_samples = 3;
  f.pipeline.record_drops = 3;
  f.link.transport = "file:x.bin";
  f.link.connected = true;
  return f;
}

TEST(StatusMessage, OfflineFactsGiveReplaysFields) {
  const nlohmann::json j = status_message(rotating());
  EXPECT_EQ(j["type"], "status");
  EXPECT_EQ(j["v"], 1);
  EXPECT_EQ(j["state"], "rotating");
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 12.5);
  EXPECT_FALSE(j.contains("host_time"));
  const nlohmann::json& c = j["counters"];
  EXPECT_EQ(c["samples"], 1250);
  EXPECT_EQ(c["frames"], 1300);
  EXPECT_EQ(c["samples_lost"], 3);
  EXPECT_EQ(c["record_drops"], 3);
  for (const char* removed : {"queue_drops", "input_drops", "output_drops"}) EXPECT_FALSE(c.contains(removed)) << removed;
  EXPECT_EQ(c["subscribers"], 0);
  EXPECT_EQ(c["published"], 0);
  for (const char* live_only : {"requests", "imu_messages", "record_errors", "host_edges"})
    EXPECT_FALSE(c.contains(live_only)) << live_only;
  EXPECT_EQ(j["link"]["transport"], "file:x.bin");
  EXPECT_EQ(j["link"]["connected"], true);
  EXPECT_FALSE(j["link"].contains("last_error"));
}

TEST(StatusMessage, TheInstallationsStandstillEstimates) {
  StatusFacts f = rotating();
  nlohmann::json j = status_message(f);
  EXPECT_EQ(j["installation"]["g_sensitivity"], "no_site");
  EXPECT_FALSE(j["installation"].contains("g_sensitivity_dps_per_g"));
  EXPECT_FALSE(j["installation"].contains("standstill_refused")) << "none refused";
  EXPECT_EQ(j["installation"]["in_plane_scale"], "no_site");
  EXPECT_FALSE(j["installation"].contains("in_plane_scale_standing_s"));
  EXPECT_FALSE(j["bias"].contains("in_plane_scale"));
  f.rm.g_sensitivity_state = GSensitivityState::estimated;
  f.rm.g_sensitivity = Eigen::Vector2d(0.001, 0.002) / (rad_to_deg * standard_gravity);
  f.rm.g_sensitivity_s = 42.0;
  f.rm.refused_axial_gyro = 2;
  f.rm.in_plane_scale_state = GravityFitState::estimated;
  f.rm.in_plane_scale = -6.4e-4;
  f.rm.in_plane_scale_s = 75.0;
  f.rm.refused_in_plane_scale = 1;
  j = status_message(f);
  EXPECT_EQ(j["installation"]["in_plane_scale"], "estimated");
  EXPECT_DOUBLE_EQ(j["installation"]["in_plane_scale_standing_s"].get<double>(), 75.0);
  EXPECT_DOUBLE_EQ(j["bias"]["in_plane_scale"].get<double>(), -6.4e-4);
  const nlohmann::json& inst = j["installation"];
  EXPECT_EQ(inst["g_sensitivity"], "estimated");
  EXPECT_NEAR(inst["g_sensitivity_dps_per_g"][0].get<double>(), 0.001, 1e-12);
  EXPECT_TRUE(inst["g_sensitivity_dps_per_g"][1].is_null()) << "a not measured (no azimuth)";
  EXPECT_DOUBLE_EQ(inst["g_sensitivity_standing_s"].get<double>(), 42.0);
  f.rm.g_sensitivity_a_known = true;
  EXPECT_NEAR(status_message(f)["installation"]["g_sensitivity_dps_per_g"][1].get<double>(), 0.002, 1e-12);
  EXPECT_EQ(inst["standstill_refused"]["axial_gyro"], 2);
  EXPECT_EQ(inst["standstill_refused"]["g_sensitivity"], 0);
  EXPECT_EQ(inst["standstill_refused"]["in_plane_scale"], 1);
}

TEST(StatusMessage, ServiceFactsAddHostTimeAndControlCounters) {
  StatusFacts f = rotating();
  f.service.emplace();
  f.service->host_time = 1.7e9;
  f.service->requests = 4;
  f.service->imu_messages = 99;
  f.host_edges = 5;
  const nlohmann::json j = status_message(f);
  EXPECT_DOUBLE_EQ(j["host_time"].get<double>(), 1.7e9);
  const nlohmann::json& c = j["counters"];
  EXPECT_EQ(c["requests"], 4);
  EXPECT_EQ(c["imu_messages"], 99);
  for (const char* removed : {"queue_drops", "input_drops", "output_drops"}) EXPECT_FALSE(c.contains(removed)) << removed;
  EXPECT_EQ(c["host_edges"], 5);
  EXPECT_EQ(c["host_edges_dropped"], 0);
}

TEST(StatusMessage, NoDataAndConfiguringOverTheCoresState) {
  StatusFacts none;  // nothing seen yet
  nlohmann::json j = status_message(none);
  EXPECT_EQ(j["state"], "no_data");
  EXPECT_FALSE(j.contains("t")) << "absent means unknown";
  StatusFacts stale = rotating();
  stale.since_sample_s = no_data_after_s + 0.5;
  j = status_message(stale);
  EXPECT_EQ(j["state"], "no_data");
  EXPECT_TRUE(j.contains("t"));
  StatusFacts down = rotating();
  down.link_up = false;
  EXPECT_EQ(status_message(down)["state"], "no_data");
  StatusFacts cfg = rotating();
  cfg.configuring = true;
  EXPECT_EQ(status_message(cfg)["state"], "configuring");
}

using pipeline::test::Stages;

RmOptions continuous() {
  RmOptions o;
  o.mode = RmMode::continuous;
  return o;
}

pipeline::LinkNote link_note(pipeline::LinkChange c, std::string text) {
  pipeline::LinkNote n;
  n.change = c;
  n.text = std::move(text);
  return n;
}

TEST(OutputStage, WithoutLinkEventsTheLinkStillShowsInStatus) {
  Stages st(continuous(), false, {"configured", false});
  st.output.link(link_note(pipeline::LinkChange::up, "file:a.bin"), NAN);
  Output imu;
  imu.t_ns = 3 * ns_per_second;
  imu.dt = 0.01;
  st.output.on_output(imu);
  st.output.send_status(0.0, false);
  ASSERT_EQ(st.sink.messages.size(), 2u) << "imu and status, no link_up event";
  EXPECT_EQ(st.sink.messages[0].first, publish::Stream::imu);
  const nlohmann::json s = st.sink.last(publish::Stream::status);
  EXPECT_EQ(s["link"]["transport"], "file:a.bin");
  EXPECT_EQ(s["link"]["connected"], true);
  EXPECT_FALSE(s.contains("host_time"));
  EXPECT_EQ(st.output.imu_messages(), 1u);
}

TEST(OutputStage, LinkChangesAreEventsAndImuIsSkippedWithoutReceivers) {
  Stages st(continuous(), true, {"tcp:127.0.0.1:1", true});
  st.sink.imu = false;
  st.output.link(link_note(pipeline::LinkChange::down, "connection refused"), NAN);
  st.output.on_output(Output{});
  ASSERT_EQ(st.sink.messages.size(), 1u);
  const nlohmann::json e = nlohmann::json::parse(st.sink.messages[0].second);
  EXPECT_EQ(e["event"], "link_down");
  EXPECT_EQ(e["detail"], "connection refused");
  EXPECT_FALSE(e.contains("t"));
  const nlohmann::json s = nlohmann::json::parse(st.output.status_text());
  EXPECT_EQ(s["link"]["transport"], "tcp:127.0.0.1:1");
  EXPECT_EQ(s["link"]["last_error"], "connection refused");
  EXPECT_EQ(s["state"], "no_data");
  EXPECT_EQ(st.output.imu_messages(), 1u);
}

TEST(ImuRawFormatter, TheSampleAsReportedWithItsSeq) {
  ImuRawFormatter f;
  ImuSample s;
  s.t_ns = from_sample_time_fine(4290813764);  // 429081.3764 s
  s.acc = Eigen::Vector3d(0.0123, -0.0045, 9.80612345678);
  s.gyr = Eigen::Vector3d(2.618, -3.4e-05, 1.0 / 3.0);
  const nlohmann::json j = nlohmann::json::parse(f.format(s, 42, 1.797e9 + 0.25));
  EXPECT_EQ(j["type"], "imu_raw");
  EXPECT_EQ(j["v"], 1);
  EXPECT_EQ(j["seq"], 42);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 429081.3764);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["acc"][k].get<double>(), s.acc[k], 1e-8 * std::abs(s.acc[k]));
    EXPECT_NEAR(j["gyr"][k].get<double>(), s.gyr[k], 1e-8 * std::abs(s.gyr[k]));
  }
  EXPECT_DOUBLE_EQ(j["host_time"].get<double>(), 1.797e9 + 0.25);
  EXPECT_EQ(j.size(), 7u) << j.dump();
  const nlohmann::json offline = nlohmann::json::parse(f.format(s, 43));
  EXPECT_FALSE(offline.contains("host_time")) << "absent offline";
  EXPECT_EQ(offline["seq"], 43);
}

TEST(OutputStage, ImuRawGoesOutOnlyWhenSomeoneReceivesIt) {
  Stages st(continuous());
  ImuSample raw;
  raw.t_ns = 1'500'000'000;
  st.output.raw(raw, 7, std::nullopt);
  ASSERT_EQ(st.sink.messages.size(), 1u);
  EXPECT_EQ(st.sink.messages[0].first, publish::Stream::imu_raw);
  EXPECT_EQ(nlohmann::json::parse(st.sink.messages[0].second)["seq"], 7);
  st.sink.raw = false;
  st.output.raw(raw, 8, std::nullopt);
  EXPECT_EQ(st.sink.messages.size(), 1u);
  EXPECT_EQ(st.output.imu_messages(), 0u) << "imu_raw is not an imu message";
}

TEST(JsonlSink, ImuRawOnlyWithRaw) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  JsonlSink plain(f);
  EXPECT_FALSE(plain.has_receivers(publish::Stream::imu_raw));
  plain.send(publish::Stream::imu_raw, R"({"type":"imu_raw"})");
  EXPECT_EQ(plain.lines(), 0u);
  JsonlSink raw(f, true);
  EXPECT_TRUE(raw.has_receivers(publish::Stream::imu_raw));
  EXPECT_TRUE(raw.has_receivers(publish::Stream::imu));
  raw.send(publish::Stream::imu_raw, R"({"type":"imu_raw"})");
  EXPECT_EQ(raw.lines(), 1u);
  std::fclose(f);
}

TEST(JsonlSink, OneLineAMessageOfEveryStream) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  JsonlSink sink(f);
  EXPECT_TRUE(sink.has_receivers(publish::Stream::imu));
  EXPECT_TRUE(sink.has_receivers(publish::Stream::status));
  sink.send(publish::Stream::imu, R"({"type":"imu"})");
  sink.send(publish::Stream::event, R"({"type":"event"})");
  EXPECT_EQ(sink.lines(), 2u);
  std::rewind(f);
  char buf[128] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  EXPECT_EQ(std::string(buf, n), "{\"type\":\"imu\"}\n{\"type\":\"event\"}\n");
}

}  // namespace
}  // namespace rimu
