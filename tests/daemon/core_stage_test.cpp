// CoreStage: seq numbering, host_time from the sample's mapping, status from counters,
// link changes in order, and a fresh engine when the device restarted (on a new link, or
// within one link when device time goes back and goes on from there).
#include <gtest/gtest.h>

#include "daemon/pipeline/core_stage.hpp"
#include "tests/daemon/pipeline_test_support.hpp"

namespace rimu::pipeline {
namespace {

using test::CaptureOutput;

RmOptions continuous() {
  RmOptions o;
  o.mode = RmMode::continuous;
  return o;
}

SampleIn sample(double t, double unix_offset = 0, bool mapped = false) {
  SampleIn s;
  s.sample.t = t;
  s.sample.acc = Eigen::Vector3d(0, 0, 9.81);
  s.has_time_map = mapped;
  s.unix_offset = unix_offset;
  return s;
}

TEST(CoreStage, NumbersOutputsAndStampsHostTime) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 50; ++k) core.handle(sample(10.0 + 0.01 * k, 1.7e9, true));
  const auto imu = out.all<ImuOut>();
  ASSERT_FALSE(imu.empty());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i].seq, i);
    ASSERT_TRUE(imu[i].has_host_time);
    EXPECT_DOUBLE_EQ(imu[i].host_time, imu[i].out.t + 1.7e9);
  }
  EXPECT_EQ(PipelineStats::get(stats.samples_in), 50u);
}

TEST(CoreStage, RawSamplesOnlyWhileWantedNumberedOverEverySample) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 5; ++k) core.handle(sample(10.0 + 0.01 * k, 1.7e9, true));
  EXPECT_TRUE(out.all<ImuRawOut>().empty()) << "not wanted: nothing handed on";
  core.set_raw_wanted(true);
  for (int k = 5; k < 10; ++k) {
    SampleIn s = sample(10.0 + 0.01 * k, 1.7e9, k % 2 == 0);
    s.sample.gyr = Eigen::Vector3d(0.1 * k, -0.2, 2.6);
    core.handle(s);
  }
  const auto raw = out.all<ImuRawOut>();
  ASSERT_EQ(raw.size(), 5u);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const int k = static_cast<int>(i) + 5;
    EXPECT_EQ(raw[i].seq, static_cast<std::uint64_t>(k)) << "seq counts every sample, wanted or not";
    EXPECT_DOUBLE_EQ(raw[i].sample.t, 10.0 + 0.01 * k);
    EXPECT_DOUBLE_EQ(raw[i].sample.gyr.x(), 0.1 * k) << "as reported: no compensation";
    EXPECT_EQ(raw[i].has_host_time, k % 2 == 0);
    if (raw[i].has_host_time) {
      EXPECT_DOUBLE_EQ(raw[i].host_time, raw[i].sample.t + 1.7e9);
    }
  }
  core.set_raw_wanted(false);
  core.handle(sample(10.2));
  EXPECT_EQ(out.all<ImuRawOut>().size(), 5u);
}

TEST(CoreStage, NoMappingNoHostTime) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 10; ++k) core.handle(sample(0.01 * k));
  for (const ImuOut& o : out.all<ImuOut>()) EXPECT_FALSE(o.has_host_time);
}

TEST(CoreStage, CountersBecomeStatusAndLinksPassInOrder) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  LinkIn up;
  up.change = LinkChange::up;
  up.text = "tcp:1.2.3.4:5";
  core.handle(up);
  core.handle(sample(1.0));
  CountersIn c;
  c.stream.samples = 1;
  c.link_up = true;
  core.handle(c);
  ASSERT_GE(out.events.size(), 3u);
  const auto links = out.all<LinkOut>();
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0].link.text.view(), "tcp:1.2.3.4:5");
  EXPECT_TRUE(std::isnan(links[0].t));
  const auto st = out.all<StatusOut>();
  ASSERT_EQ(st.size(), 1u);
  EXPECT_DOUBLE_EQ(st[0].t, 1.0);
  EXPECT_EQ(st[0].rm.counters.samples, 1u);
  EXPECT_EQ(st[0].input.stream.samples, 1u);
}

bool restarted(const CaptureOutput& out) {
  for (const EventOut& e : out.all<EventOut>())
    if (e.event.view() == "stream_restarted") return true;
  return false;
}

TEST(CoreStage, ADeviceRestartOnANewLinkStartsTheEngineAfresh) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 100; ++k) core.handle(sample(50.0 + 0.01 * k));
  EXPECT_EQ(core.status().counters.samples, 100u);
  // One sample going back, then the old time line again: a damaged frame, dropped by the
  // engine (counted) once the next sample shows it; no restart.
  core.handle(sample(1.0));
  core.handle(sample(51.0));
  EXPECT_EQ(core.status().counters.samples_out_of_order, 1u);
  EXPECT_EQ(core.status().counters.samples, 102u);  // every sample received counts
  EXPECT_FALSE(restarted(out));
  LinkIn up;
  up.change = LinkChange::up;
  core.handle(up);
  core.handle(sample(0.5));
  EXPECT_EQ(core.status().counters.samples, 103u) << "the counters go on over the restart";
  EXPECT_EQ(core.status().counters.samples_out_of_order, 1u) << "the old engine's count is kept";
  EXPECT_TRUE(restarted(out));
  // seq continues across the restart.
  const auto imu = out.all<ImuOut>();
  for (std::size_t i = 1; i < imu.size(); ++i) EXPECT_EQ(imu[i].seq, imu[i - 1].seq + 1);
  // A new link whose device time continues: same engine.
  core.handle(up);
  core.handle(sample(0.51));
  EXPECT_EQ(core.status().counters.samples, 104u);
}

TEST(CoreStage, DeviceTimeGoingBackAndOnWithinALinkRestartsTheEngine) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 100; ++k) core.handle(sample(5000.0 + 0.01 * k));
  ReedEdge held;
  held.t = 0.005;
  held.closed = true;
  held.lost_before = 7;  // the bridge's seq gap across the restart
  core.handle(sample(0.0));  // held until the next sample decides
  core.handle(EdgeIn{held});
  EXPECT_FALSE(restarted(out));
  core.handle(sample(0.01));  // goes on from the sample that went back: a restart
  EXPECT_TRUE(restarted(out));
  EXPECT_EQ(core.status().counters.samples, 102u) << "summed over the engines, like the link counters";
  EXPECT_EQ(core.status().counters.samples_out_of_order, 0u);
  EXPECT_EQ(core.status().counters.edges, 1u);
  EXPECT_EQ(core.status().counters.edges_lost, 0u) << "the fresh engine lost nothing";
  const auto st = [&] {
    core.handle(CountersIn{});
    return out.all<StatusOut>().back();
  }();
  EXPECT_DOUBLE_EQ(st.t, 0.01);
  // The restart's event comes after the old engine's last outputs, before the new ones.
  std::size_t event_at = 0, last_old = 0, first_new = out.events.size();
  for (std::size_t i = 0; i < out.events.size(); ++i) {
    if (const auto* e = std::get_if<EventOut>(&out.events[i]); e && e->event.view() == "stream_restarted") event_at = i;
    if (const auto* o = std::get_if<ImuOut>(&out.events[i])) {
      if (o->out.t > 1000.0) last_old = i;
      else first_new = std::min(first_new, i);
    }
  }
  EXPECT_LT(last_old, event_at);
  EXPECT_LT(event_at, first_new);
}

TEST(CoreStage, ASampleGoingBackAtTheEndOrBeforeALinkChangeIsOutOfOrder) {
  CaptureOutput out;
  PipelineStats stats;
  CoreStage core(continuous(), out, stats);
  for (int k = 0; k < 10; ++k) core.handle(sample(10.0 + 0.01 * k));
  core.handle(sample(1.0));
  LinkIn down;
  down.change = LinkChange::down;
  core.handle(down);
  EXPECT_EQ(core.status().counters.samples_out_of_order, 1u);
  core.handle(sample(1.0));
  core.finish();
  EXPECT_FALSE(restarted(out));
}

TEST(CoreStage, AFullQueueCountsOutputDrops) {
  struct Refuse final : OutputSink {
    bool push(const OutputEvent&) override { return false; }
  } refuse;
  PipelineStats stats;
  CoreStage core(continuous(), refuse, stats);
  for (int k = 0; k < 20; ++k) core.handle(sample(0.01 * k));
  EXPECT_GT(PipelineStats::get(stats.output_drops), 0u);
}

TEST(FixedText, CutsAtACharacterBoundary) {
  FixedText<5> t("ab\xe2\x80\x94" "cd");  // "ab—cd": the dash is 3 bytes (2..4)
  EXPECT_EQ(t.view(), "ab\xe2\x80\x94");
  FixedText<4> u("ab\xe2\x80\x94");
  EXPECT_EQ(u.view(), "ab");
  FixedText<8> v("short");
  EXPECT_EQ(v.view(), "short");
  v = std::string("x");
  EXPECT_EQ(v.view(), "x");
}

}  // namespace
}  // namespace rimu::pipeline
