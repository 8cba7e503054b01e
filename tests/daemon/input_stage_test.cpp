// InputStage: chunking never changes what comes out; the recorder tap gets the input
// bytes; the host clock maps each read's arrival; host-timed edges are spliced into the
// stream in time order and the tapped stream decodes to exactly what the stage handed on
// (so a recording replays the same).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "config/daemon_config.hpp"
#include "config/json_reader.hpp"
#include "daemon/pipeline/input_stage.hpp"
#include "tests/daemon/pipeline_test_support.hpp"

namespace rimu::pipeline {
namespace {

using test::CaptureBytes;
using test::DecodedStream;
using test::StampingCapture;

/// Device seconds of stream position `pos` (`samples` at 100 Hz spread over `size` bytes).
double time_at(std::size_t pos, std::size_t size, int samples) {
  return static_cast<double>(pos) / static_cast<double>(size) * samples / 100.0;
}

/// Feeds `bytes` (`samples` at 100 Hz) in random pieces (1..max) with arrival times =
/// stream time + delay.
void feed_random(InputStage& stage, const std::vector<std::uint8_t>& bytes, int samples, std::mt19937& rng,
                 std::size_t max, double base_delay_s = 0.05) {
  std::size_t i = 0;
  while (i < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - i, 1 + rng() % max);
    const double t = time_at(i + n, bytes.size(), samples);
    const double delay = base_delay_s + 0.001 * static_cast<double>(rng() % 5);
    stage.feed(std::span<const std::uint8_t>(bytes.data() + i, n), ArrivalTime{100.0 + t + delay, 1.7e9 + t + delay});
    i += n;
  }
}

TEST(InputStage, ChunkingDoesNotChangeTheOutputAndTheTapGetsEveryByte) {
  const std::vector<std::uint8_t> stream = test::synthetic_stream(500);
  const auto reference = DecodedStream::of(stream);
  ASSERT_EQ(reference.size(), 500u);
  for (std::size_t max : {1u, 7u, 64u, 4096u}) {
    HostClock clock;
    StampingCapture sink(clock);
    CaptureBytes tap;
    InputStage stage({}, clock, &tap);
    stage.link_up(sink);
    std::mt19937 rng(static_cast<unsigned>(max));
    feed_random(stage, stream, 500, rng, max);
    EXPECT_EQ(sink.items, reference) << "pieces up to " << max;
    EXPECT_EQ(tap.bytes, stream);
    EXPECT_GT(tap.flushes, 0);
  }
}

TEST(InputStage, SamplesCarryTheHostTimeMapping) {
  const std::vector<std::uint8_t> stream = test::synthetic_stream(200, 100.0, 5000000, false);
  HostClock clock;
  StampingCapture sink(clock);
  InputStage stage({}, clock, nullptr);
  stage.link_up(sink);
  std::mt19937 rng(1);
  feed_random(stage, stream, 200, rng, 54);
  ASSERT_EQ(sink.offsets.size(), 200u);
  for (const std::optional<double>& offset : sink.offsets) {
    ASSERT_TRUE(offset);
    // UNIX − device: the feed's UNIX clock is 1.7e9 + stream time + delay, device time 500 s + stream time.
    EXPECT_NEAR(*offset, 1.7e9 - 500.0 + 0.05, 0.02);
  }
}

/// Feeds a garbage-free synthetic stream frame by frame, each frame in 1–3 pieces, with
/// arrival = 100 s + device time + 50 ms + jitter; calls before_frame(k) before frame k.
template <class BeforeFrame>
void feed_frames(InputStage& stage, const std::vector<std::uint8_t>& stream, int n, std::mt19937& rng,
                 BeforeFrame&& before_frame) {
  const std::size_t frame = stream.size() / static_cast<std::size_t>(n);
  for (int k = 0; k < n; ++k) {
    before_frame(k);
    const double t = 0.01 * k;
    const double at = 100.0 + t + 0.05 + 0.0005 * static_cast<double>(rng() % 4);
    std::size_t i = static_cast<std::size_t>(k) * frame;
    const std::size_t end = i + frame;
    while (i < end) {
      const std::size_t m = std::min<std::size_t>(end - i, 1 + rng() % frame);
      stage.feed(std::span<const std::uint8_t>(stream.data() + i, m), ArrivalTime{at, 1.7e9 + t});
      i += m;
    }
  }
}

reed::HostEdge edge_at(double device_t, bool closed) {
  reed::HostEdge e;
  e.host_ns = static_cast<std::int64_t>(std::llround((100.0 + device_t + 0.05) * 1e9));
  e.closed = closed;
  return e;
}

TEST(InputStage, HostEdgesAreSplicedInTimeOrderAndTheTapDecodesTheSame) {
  const int n = 1000;
  const std::vector<std::uint8_t> stream = test::synthetic_stream(n, 100.0, 0, false);
  ASSERT_EQ(stream.size() % n, 0u);
  InputStageOptions o;
  o.host_edges = true;
  HostClock clock;
  StampingCapture sink(clock);
  CaptureBytes tap;
  InputStage stage(o, clock, &tap);
  stage.link_up(sink);
  std::mt19937 rng(3);
  // An edge every 0.3 s, between two samples, delivered before the later sample arrives.
  std::vector<double> planned;
  for (double e = 0.503; e < 9.5; e += 0.3) planned.push_back(e);
  std::size_t next = 0;
  feed_frames(stage, stream, n, rng, [&](int k) {
    while (next < planned.size() && planned[next] < 0.01 * k) {
      stage.host_edge(edge_at(planned[next], next % 2 == 0));
      ++next;
    }
  });
  const auto live = sink.items;
  std::vector<double> edge_t;
  double last_sample_t = -1;
  for (std::size_t k = 0; k < live.size(); ++k) {
    if (live[k].edge) {
      edge_t.push_back(live[k].t);
      EXPECT_GE(live[k].t, last_sample_t) << "edge before the sample it follows, item " << k;
      EXPECT_EQ(live[k].closed, (edge_t.size() - 1) % 2 == 0);
    } else {
      EXPECT_GE(live[k].t, last_sample_t);
      last_sample_t = live[k].t;
    }
  }
  ASSERT_EQ(edge_t.size(), planned.size());
  // Edge times land where they happened, within the clock model's jitter (≤ 2 ms here).
  for (std::size_t i = 0; i < planned.size(); ++i) EXPECT_NEAR(edge_t[i], planned[i], 0.0021) << i;
  // The recording (the tapped stream) decodes to exactly the same samples and edges.
  EXPECT_EQ(DecodedStream::of(tap.bytes), live);
  EXPECT_EQ(tap.bytes.size(), stream.size() + planned.size() * (xbus::bridge_edge_payload_size + 5));
}

TEST(InputStage, ALateHostEdgeFollowsTheLastSampleInsteadOfGoingBackInTime) {
  const int n = 300;
  const std::vector<std::uint8_t> stream = test::synthetic_stream(n, 100.0, 0, false);
  InputStageOptions o;
  o.host_edges = true;
  HostClock clock;
  StampingCapture sink(clock);
  CaptureBytes tap;
  InputStage stage(o, clock, &tap);
  stage.link_up(sink);
  std::mt19937 rng(5);
  feed_frames(stage, stream, n, rng, [&](int k) {
    if (k == 200) stage.host_edge(edge_at(1.505, true));  // 45 ms late: samples to 1.99 s are through
  });
  const auto live = sink.items;
  double last_sample_t = -1;
  int edges = 0;
  for (const auto& item : live) {
    if (item.edge) {
      ++edges;
      EXPECT_DOUBLE_EQ(item.t, last_sample_t);  // clamped to the last sample, still in order
    } else {
      last_sample_t = item.t;
    }
  }
  EXPECT_EQ(edges, 1);
  EXPECT_EQ(DecodedStream::of(tap.bytes), live);
}

TEST(InputStage, HostEdgesAreDroppedWithoutALinkOrAClock) {
  InputStageOptions o;
  o.host_edges = true;
  HostClock clock;
  StampingCapture sink(clock);
  InputStage stage(o, clock, nullptr);
  stage.host_edge({1'000'000'000, true, 0});  // link down
  stage.link_up(sink);
  stage.host_edge({1'000'000'000, true, 0});  // no sample yet: no clock mapping
  EXPECT_EQ(stage.host_edges_dropped(), 2u);
}

TEST(InputStage, CountersSumOverLinks) {
  const std::vector<std::uint8_t> stream = test::synthetic_stream(100, 100.0, 0, false);
  HostClock clock;
  StampingCapture sink(clock);
  InputStage stage({}, clock, nullptr);
  stage.link_up(sink);
  stage.feed(stream, ArrivalTime::now());
  stage.link_down();
  EXPECT_FALSE(stage.link_is_up());
  stage.feed(stream, ArrivalTime::now());  // while down: ignored
  stage.link_up(sink);
  stage.feed(stream, ArrivalTime::now());
  EXPECT_EQ(stage.stream_counters().samples, 200u);
  EXPECT_EQ(stage.frame_counters().frames, 200u);
  EXPECT_EQ(sink.samples.size(), 200u);
  const CountersIn c = stage.counters();
  EXPECT_EQ(c.stream.samples, 200u);
  EXPECT_EQ(c.frames.frames, 200u);
  EXPECT_TRUE(c.link_up);
  EXPECT_GE(clock.since_sample_s(ArrivalTime::now().mono_s), 0.0);
}

TEST(InputStage, IncrementsBecomeIntervalMeanSamplesAndBadOnesAreCounted) {
  // The stage as rimud configures it from `device.inertial: increments` at 50 Hz.
  const config::DaemonConfig cfg = config::load_daemon_config(
      config::parse_json_with_comments(R"({"device":{"inertial":"increments","output_rate_hz":50}})", "t.json"));
  InputStageOptions o;
  o.stream = cfg.stream;
  const Eigen::Vector3d rate(0.01, -0.02, 2.617993877991494);  // 150 °/s about the axis
  const Eigen::Vector3d force(0.1, 0.0, 9.80665);
  const double dt = 0.02;
  std::vector<std::uint8_t> stream;
  xbus::Mtdata2Writer w;
  for (std::uint16_t k = 0; k < 20; ++k) {
    const double angle = rate.norm() * dt;
    Eigen::Vector4d q;
    q << std::cos(angle / 2), rate.normalized() * std::sin(angle / 2);
    if (k == 7) q *= 1.01;  // far from a unit quaternion: counted, not used
    w.clear();
    w.add_u16(xbus::xdi::packet_counter, k)
        .add_u32(xbus::xdi::sample_time_fine, 1000u + 200u * k)
        .add_vector(xbus::xdi::delta_v, force * dt, xbus::Precision::float64)
        .add_vector4(xbus::xdi::delta_q, q, xbus::Precision::float64)
        .add_u32(xbus::xdi::status_word, 0);
    w.append_frame_to(stream);
  }
  HostClock clock(false);
  StampingCapture sink(clock);
  InputStage stage(o, clock, nullptr);
  stage.link_up(sink);
  stage.feed(stream, ArrivalTime{100.0, 1.7e9});
  const std::vector<ImuSample>& samples = sink.samples;
  ASSERT_EQ(samples.size(), 19u);
  // DeltaV in the interval's end frame (sensor.deltav_frame's default): turned back half of
  // DeltaQ's rotation into the mid frame.
  const Eigen::Vector3d mid = Eigen::AngleAxisd(0.5 * rate.norm() * dt, rate.normalized()) * force;
  for (const ImuSample& s : samples) {  // the first too: the nominal interval is 1 / 50 Hz
    EXPECT_NEAR((s.gyr - rate).norm(), 0.0, 1e-12) << s.t_ns;
    EXPECT_NEAR((s.acc - mid).norm(), 0.0, 1e-12) << s.t_ns;
    EXPECT_EQ(s.kind, SampleKind::increments);
  }
  EXPECT_EQ(stage.stream_counters().mtdata2_errors, 1u);
  EXPECT_EQ(stage.stream_counters().samples, 19u);
}

TEST(PeekSampleTimeFine, FindsTheItem) {
  xbus::Mtdata2Writer w;
  w.add_u16(xbus::xdi::packet_counter, 1).add_u32(xbus::xdi::sample_time_fine, 0x01020304);
  EXPECT_EQ(xbus::peek_sample_time_fine(w.payload()), 0x01020304u);
  w.clear();
  w.add_u16(xbus::xdi::packet_counter, 1);
  EXPECT_FALSE(xbus::peek_sample_time_fine(w.payload()));
  const std::uint8_t broken[] = {0x10, 0x60, 0x09, 1, 2};
  EXPECT_FALSE(xbus::peek_sample_time_fine(broken));
}

}  // namespace
}  // namespace rimu::pipeline
