// The one `status` builder (status_message) and the output stage that gathers its facts
// (OutputPump with a MessageSink): what replay writes and what the live daemon adds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "daemon/jsonl_sink.hpp"
#include "daemon/message_format.hpp"
#include "daemon/output_pump.hpp"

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
  f.pipeline.input_drops = 1;
  f.pipeline.output_drops = 2;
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
  EXPECT_EQ(c["queue_drops"], 3);
  EXPECT_EQ(c["subscribers"], 0);
  EXPECT_EQ(c["published"], 0);
  for (const char* live_only : {"requests", "input_drops", "imu_messages", "record_errors", "host_edges"})
    EXPECT_FALSE(c.contains(live_only)) << live_only;
  EXPECT_EQ(j["link"]["transport"], "file:x.bin");
  EXPECT_EQ(j["link"]["connected"], true);
  EXPECT_FALSE(j["link"].contains("last_error"));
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
  EXPECT_EQ(c["input_drops"], 1);
  EXPECT_EQ(c["output_drops"], 2);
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

/// Keeps every message.
struct CaptureSink final : MessageSink {
  std::vector<std::pair<publish::Stream, std::string>> messages;
  bool imu = true;
  bool raw = true;
  bool has_receivers(publish::Stream s) const override {
    return s == publish::Stream::imu ? imu : s == publish::Stream::imu_raw ? raw : true;
  }
  void send(publish::Stream s, std::string_view m) override { messages.emplace_back(s, std::string(m)); }
  nlohmann::json last(publish::Stream s) const {
    for (auto it = messages.rbegin(); it != messages.rend(); ++it)
      if (it->first == s) return nlohmann::json::parse(it->second);
    return nullptr;
  }
};

TEST(OutputPump, WithoutLinkEventsTheLinkStillShowsInStatus) {
  CaptureSink sink;
  pipeline::PipelineStats stats;
  LiveSummary summary;
  OutputPumpOptions o;
  o.transport = "configured";
  o.link_events = false;
  OutputPump pump(sink, stats, summary, o);
  pipeline::LinkOut up;
  up.link.change = pipeline::LinkChange::up;
  up.link.text = "file:a.bin";
  pump.handle(up);
  pipeline::ImuOut imu;
  imu.out.t = 3.0;
  imu.out.dt = 0.01;
  pump.handle(imu);
  pipeline::StatusOut st;
  st.t = 3.0;
  st.input.link_up = true;
  st.input.since_sample_s = 0.0;
  pump.handle(st);
  ASSERT_EQ(sink.messages.size(), 2u) << "imu and status, no link_up event";
  EXPECT_EQ(sink.messages[0].first, publish::Stream::imu);
  const nlohmann::json s = sink.last(publish::Stream::status);
  EXPECT_EQ(s["link"]["transport"], "file:a.bin");
  EXPECT_EQ(s["link"]["connected"], true);
  EXPECT_FALSE(s.contains("host_time"));
  EXPECT_EQ(pump.imu_messages(), 1u);
}

TEST(OutputPump, LinkChangesAreEventsAndImuIsSkippedWithoutReceivers) {
  CaptureSink sink;
  sink.imu = false;
  pipeline::PipelineStats stats;
  LiveSummary summary;
  OutputPump pump(sink, stats, summary, OutputPumpOptions{"tcp:127.0.0.1:1"});
  pipeline::LinkOut down;
  down.link.change = pipeline::LinkChange::down;
  down.link.text = "connection refused";
  down.t = NAN;
  pump.handle(down);
  pump.handle(pipeline::ImuOut{});
  ASSERT_EQ(sink.messages.size(), 1u);
  const nlohmann::json e = nlohmann::json::parse(sink.messages[0].second);
  EXPECT_EQ(e["event"], "link_down");
  EXPECT_EQ(e["detail"], "connection refused");
  EXPECT_FALSE(e.contains("t"));
  const nlohmann::json s = nlohmann::json::parse(pump.status_text());
  EXPECT_EQ(s["link"]["last_error"], "connection refused");
  EXPECT_EQ(s["state"], "no_data");
  EXPECT_EQ(pump.imu_messages(), 1u);
}

TEST(ImuRawFormatter, TheSampleAsReportedWithItsSeq) {
  ImuRawFormatter f;
  ImuSample s;
  s.t = 429081.3764;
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

TEST(OutputPump, ImuRawGoesOutOnlyWhenSomeoneReceivesIt) {
  CaptureSink sink;
  pipeline::PipelineStats stats;
  LiveSummary summary;
  OutputPump pump(sink, stats, summary, OutputPumpOptions{"x"});
  pipeline::ImuRawOut raw;
  raw.sample.t = 1.5;
  raw.seq = 7;
  pump.handle(raw);
  ASSERT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(sink.messages[0].first, publish::Stream::imu_raw);
  EXPECT_EQ(nlohmann::json::parse(sink.messages[0].second)["seq"], 7);
  sink.raw = false;
  pump.handle(raw);
  EXPECT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(pump.imu_messages(), 0u) << "imu_raw is not an imu message";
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
