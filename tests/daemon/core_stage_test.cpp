// CoreStage (with the output stage after it, as the Pipeline wires them): seq numbering,
// host_time from the host clock's mapping, imu_raw while wanted, status, link changes in
// order, and a fresh engine when the device restarted (on a new link, or within one link
// when device time goes back and goes on from there).
#include <gtest/gtest.h>

#include <cmath>

#include "daemon/pipeline/core_stage.hpp"
#include "tests/daemon/pipeline_test_support.hpp"

namespace rimu::pipeline {
namespace {

using test::Stages;

RmOptions continuous() {
  RmOptions o;
  o.mode = RmMode::continuous;
  return o;
}

ImuSample at(double t) {
  ImuSample s;
  s.t_ns = *from_seconds(t);
  s.acc = Eigen::Vector3d(0, 0, 9.81);
  return s;
}

/// A sample arriving `t` after the host's 100 s, its UNIX time 1.7e9 + t.
void arrive(Stages& st, const ImuSample& s) {
  st.clock.arrived(ArrivalTime{100.0 + to_seconds(s.t_ns), 1.7e9 + to_seconds(s.t_ns)});
  st.core.on_sample(s);
}

LinkNote note(LinkChange c, std::string text = {}) {
  LinkNote n;
  n.change = c;
  n.text = std::move(text);
  return n;
}

bool restarted(const Stages& st) { return st.sink.event_at("stream_restarted") < st.sink.messages.size(); }

TEST(CoreStage, NumbersOutputsAndStampsHostTime) {
  Stages st(continuous());
  for (int k = 0; k < 50; ++k) arrive(st, at(10.0 + 0.01 * k));
  const auto imu = st.sink.all(publish::Stream::imu);
  ASSERT_FALSE(imu.empty());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i]["seq"], i);
    ASSERT_TRUE(imu[i].contains("host_time"));
    EXPECT_NEAR(imu[i]["host_time"].get<double>() - imu[i]["t"].get<double>(), 1.7e9, 1e-5);
  }
  EXPECT_EQ(PipelineStats::get(st.stats.samples_in), 50u);
  EXPECT_EQ(st.output.imu_messages(), imu.size());
}

TEST(CoreStage, RawSamplesOnlyWhileWantedNumberedOverEverySample) {
  Stages st(continuous());
  for (int k = 0; k < 5; ++k) arrive(st, at(10.0 + 0.01 * k));
  EXPECT_TRUE(st.sink.all(publish::Stream::imu_raw).empty()) << "not wanted: nothing handed on";
  st.core.set_raw_wanted(true);
  for (int k = 5; k < 10; ++k) {
    ImuSample s = at(10.0 + 0.01 * k);
    s.gyr = Eigen::Vector3d(0.1 * k, -0.2, 2.6);
    arrive(st, s);
  }
  const auto raw = st.sink.all(publish::Stream::imu_raw);
  ASSERT_EQ(raw.size(), 5u);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const int k = static_cast<int>(i) + 5;
    EXPECT_EQ(raw[i]["seq"], static_cast<std::uint64_t>(k)) << "seq counts every sample, wanted or not";
    EXPECT_NEAR(raw[i]["t"].get<double>(), 10.0 + 0.01 * k, 1e-9);
    EXPECT_NEAR(raw[i]["gyr"][0].get<double>(), 0.1 * k, 1e-9) << "as reported: no compensation";
    EXPECT_NEAR(raw[i]["host_time"].get<double>() - raw[i]["t"].get<double>(), 1.7e9, 1e-5);
  }
  st.core.set_raw_wanted(false);
  arrive(st, at(10.2));
  EXPECT_EQ(st.sink.all(publish::Stream::imu_raw).size(), 5u);
}

TEST(CoreStage, NoHostClockNoHostTime) {
  Stages st(continuous(), false);
  st.core.set_raw_wanted(true);
  for (int k = 0; k < 10; ++k) arrive(st, at(0.01 * k));
  ASSERT_FALSE(st.sink.all(publish::Stream::imu).empty());
  for (const auto& o : st.sink.all(publish::Stream::imu)) EXPECT_FALSE(o.contains("host_time"));
  for (const auto& o : st.sink.all(publish::Stream::imu_raw)) EXPECT_FALSE(o.contains("host_time"));
}

TEST(CoreStage, StatusHasTheStagesFactsAndLinksPassInOrder) {
  Stages st(continuous());
  st.core.link(note(LinkChange::up, "tcp:1.2.3.4:5"));
  arrive(st, at(1.0));
  st.output.send_status(101.5, false);
  ASSERT_GE(st.sink.messages.size(), 3u);
  const nlohmann::json up = st.sink.all(publish::Stream::event).front();
  EXPECT_EQ(up["event"], "link_up");
  EXPECT_EQ(up["detail"], "tcp:1.2.3.4:5");
  EXPECT_FALSE(up.contains("t")) << "no sample yet";
  const nlohmann::json s = st.sink.last(publish::Stream::status);
  EXPECT_DOUBLE_EQ(s["t"].get<double>(), 1.0);
  EXPECT_EQ(s["counters"]["samples"], 1);
  EXPECT_EQ(s["link"]["transport"], "tcp:1.2.3.4:5");
  EXPECT_EQ(nlohmann::json::parse(st.output.status_text())["t"], s["t"]);
}

TEST(CoreStage, WithAPeriodStatusIsPacedByDeviceTimeAfterTheSamplesOutputs) {
  Stages st(continuous(), false, {"file:x", false}, 1.0);
  for (int k = 0; k < 350; ++k) arrive(st, at(10.0 + 0.01 * k));  // 10.00 … 13.49 s
  const auto status = st.sink.all(publish::Stream::status);
  ASSERT_EQ(status.size(), 3u) << "at 11, 12 and 13 s of device time";
  for (std::size_t i = 0; i < status.size(); ++i) EXPECT_NEAR(status[i]["t"].get<double>(), 11.0 + i, 1e-9);
  // Device time going back by more than a period (a restart) paces afresh.
  for (int k = 0; k < 150; ++k) arrive(st, at(0.01 * k));
  EXPECT_EQ(st.sink.all(publish::Stream::status).size(), 4u);
  EXPECT_TRUE(restarted(st));
}

TEST(CoreStage, ADeviceRestartOnANewLinkStartsTheEngineAfresh) {
  Stages st(continuous());
  for (int k = 0; k < 100; ++k) arrive(st, at(50.0 + 0.01 * k));
  EXPECT_EQ(st.core.status().counters.samples, 100u);
  // One sample going back, then the old time line again: a damaged frame, dropped by the
  // engine (counted) once the next sample shows it; no restart.
  arrive(st, at(1.0));
  arrive(st, at(51.0));
  EXPECT_EQ(st.core.status().counters.samples_out_of_order, 1u);
  EXPECT_EQ(st.core.status().counters.samples, 102u);  // every sample received counts
  EXPECT_FALSE(restarted(st));
  st.core.link(note(LinkChange::up));
  arrive(st, at(0.5));
  EXPECT_EQ(st.core.status().counters.samples, 103u) << "the counters go on over the restart";
  EXPECT_EQ(st.core.status().counters.samples_out_of_order, 1u) << "the old engine's count is kept";
  EXPECT_TRUE(restarted(st));
  // seq continues across the restart.
  const auto imu = st.sink.all(publish::Stream::imu);
  for (std::size_t i = 1; i < imu.size(); ++i) EXPECT_EQ(imu[i]["seq"], imu[i - 1]["seq"].get<std::uint64_t>() + 1);
  // A new link whose device time continues: same engine.
  st.core.link(note(LinkChange::up));
  arrive(st, at(0.51));
  EXPECT_EQ(st.core.status().counters.samples, 104u);
}

TEST(CoreStage, DeviceTimeGoingBackAndOnWithinALinkRestartsTheEngine) {
  Stages st(continuous());
  for (int k = 0; k < 100; ++k) arrive(st, at(5000.0 + 0.01 * k));
  ReedEdge held;
  held.t_ns = 5'000'000;  // 5 ms
  held.closed = true;
  held.lost_before = 7;  // the bridge's seq gap across the restart
  arrive(st, at(0.0));  // held until the next sample decides
  st.core.on_edge(held);
  EXPECT_FALSE(restarted(st));
  arrive(st, at(0.01));  // goes on from the sample that went back: a restart
  EXPECT_TRUE(restarted(st));
  EXPECT_EQ(st.core.status().counters.samples, 102u) << "summed over the engines, like the link counters";
  EXPECT_EQ(st.core.status().counters.samples_out_of_order, 0u);
  EXPECT_EQ(st.core.status().counters.edges, 1u);
  EXPECT_EQ(st.core.status().counters.edges_lost, 0u) << "the fresh engine lost nothing";
  st.output.send_status(0.0, false);
  EXPECT_DOUBLE_EQ(st.sink.last(publish::Stream::status)["t"].get<double>(), 0.01);
  // The restart's event comes after the old engine's last outputs, before the new ones.
  const std::size_t event_at = st.sink.event_at("stream_restarted");
  std::size_t last_old = 0, first_new = st.sink.messages.size();
  for (std::size_t i = 0; i < st.sink.messages.size(); ++i) {
    if (st.sink.messages[i].first != publish::Stream::imu) continue;
    if (nlohmann::json::parse(st.sink.messages[i].second)["t"].get<double>() > 1000.0) last_old = i;
    else first_new = std::min(first_new, i);
  }
  EXPECT_LT(last_old, event_at);
  EXPECT_LT(event_at, first_new);
}

TEST(CoreStage, ASampleGoingBackAtTheEndOrBeforeALinkChangeIsOutOfOrder) {
  Stages st(continuous());
  for (int k = 0; k < 10; ++k) arrive(st, at(10.0 + 0.01 * k));
  arrive(st, at(1.0));
  st.core.link(note(LinkChange::down, "gone"));
  EXPECT_EQ(st.core.status().counters.samples_out_of_order, 1u);
  arrive(st, at(1.0));
  st.core.finish();
  EXPECT_FALSE(restarted(st));
}

}  // namespace
}  // namespace rimu::pipeline
