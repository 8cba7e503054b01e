// rimu-sim's byte stream decoded by the project's own decoder (drivers/xbus StreamDecoder):
// the samples are the simulator's (to the output precision) and the edges' times are the
// simulator's to 1 µs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/sim/rotations.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/stream_decoder.hpp"
#include "tests/core/sim/sim_test_support.hpp"
#include "tests/support/capturing_stream_sink.hpp"
#include "tools/rimu-sim/stream_encoder.hpp"

namespace rimu::sim {
namespace {

using Collect = rimu::test::CapturingStreamSink;

struct Encoded {
  test::Run run;
  std::vector<std::uint8_t> bytes;
  double t0 = 0;
};

Encoded encode(const SimOptions& o) {
  Encoded e;
  Simulator sim(o);
  StreamEncoder enc(o.output, o.sensor.rate_hz);
  SimStep step;
  while (sim.next(step)) {
    enc.append(step, e.bytes);
    e.run.samples.push_back(step.sample);
    e.run.edges.insert(e.run.edges.end(), step.edges.begin(), step.edges.end());
  }
  enc.finish(e.bytes);
  e.t0 = sim.device_time(0.0);
  return e;
}

Collect decode(const Encoded& e, const SimOptions& o, std::size_t chunk = 4096) {
  Collect c;
  xbus::StreamDecoderOptions d;
  d.bridge_mid = static_cast<std::uint8_t>(o.output.bridge_mid);
  d.frame_delay_us = o.output.frame_delay_us;
  xbus::StreamDecoder dec(c, d);
  for (std::size_t i = 0; i < e.bytes.size(); i += chunk) {
    dec.feed(std::span<const std::uint8_t>(e.bytes).subspan(i, std::min(chunk, e.bytes.size() - i)));
  }
  dec.finish();
  EXPECT_EQ(dec.frame_counters().bad_checksum, 0u);
  EXPECT_EQ(dec.counters().lost_samples, 0u);
  EXPECT_EQ(dec.counters().lost_edges, 0u);
  EXPECT_EQ(dec.counters().bad_edges, 0u);
  EXPECT_TRUE(c.messages.empty());
  EXPECT_TRUE(c.rejected.empty()) << c.rejected.front();
  return c;
}

void expect_same(const Encoded& e, const Collect& c, double tol_rel, double tol_abs, double delay_s = 0.0) {
  ASSERT_EQ(c.samples.size(), e.run.samples.size());
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    const SimSample& s = e.run.samples[i];
    const ImuSample& d = c.samples[i];
    ASSERT_EQ(to_seconds(d.t_ns), s.t) << i;  // the same double: ticks × 100 000 / 10⁹ = ticks / 10 000
    ASSERT_EQ(d.counter, s.packet_counter) << i;
    ASSERT_EQ(d.status, s.status) << i;
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(d.acc[a], s.acc[a], tol_rel * std::abs(s.acc[a]) + tol_abs) << i;
      ASSERT_NEAR(d.gyr[a], s.gyr[a], tol_rel * std::abs(s.gyr[a]) + tol_abs) << i;
    }
  }
  ASSERT_EQ(c.edges.size(), e.run.edges.size());
  double worst = 0;
  for (std::size_t i = 0; i < c.edges.size(); ++i) {
    const SimEdge& s = e.run.edges[i];
    ASSERT_EQ(c.edges[i].closed, s.closed) << i;
    EXPECT_EQ(c.edges[i].lost_before, 0u);
    const double err = to_seconds(c.edges[i].t_ns) - (e.t0 + s.t_sim);
    if (s.kind == EdgeKind::initial) {
      // The switch's level at the start can only be reported after the first frame.
      EXPECT_NEAR(err, delay_s, 1e-6);
      continue;
    }
    worst = std::max(worst, std::abs(err));
  }
  EXPECT_LT(worst, 1e-6);
}

SimOptions busy_options(double duration) {
  SimOptions o;  // every default error on
  o.duration_s = duration;
  o.platform.locked_s = 2.0;
  o.reed.bounce_s = 0.002;
  o.reed.spurious_rate_hz = 0.5;
  o.reed.miss_probability = 0.05;
  return o;
}

TEST(Stream, DecodesToTheSimulatorsSamplesAndEdges) {
  const SimOptions o = busy_options(40.0);
  const Encoded e = encode(o);
  ASSERT_GT(e.run.edges.size(), 50u);
  expect_same(e, decode(e, o), 1.0 / (1 << 23), 1e-30);  // float32: half an ulp
}

TEST(Stream, WrapsFortyHertzDelayAndOddChunks) {
  SimOptions o = busy_options(30.0);
  o.sensor.rate_hz = 40.0;
  o.output.sample_time_fine_start = 4294967295u - 50000u;  // wraps 5 s in
  o.output.packet_counter_start = 65000;
  o.output.edge_seq_start = 65530;
  o.output.frame_delay_us = 3000.0;
  const Encoded e = encode(o);
  const Collect c = decode(e, o, 7);
  expect_same(e, c, 1.0 / (1 << 23), 1e-30, 0.003);
  EXPECT_GT(c.samples.back().t_ns, from_sample_time_fine(std::int64_t{1} << 32));
}

TEST(Stream, OtherPrecisionsAndItems) {
  SimOptions o = busy_options(10.0);
  o.sensor.sampling = Sampling::point;  // the HR items are then the same values as acc/gyr
  o.output.precision = OutputPrecision::float64;
  o.output.items = {OutputItem::packet_counter, OutputItem::sample_time_fine, OutputItem::acceleration_hr,
                    OutputItem::rate_of_turn_hr, OutputItem::status_word, OutputItem::delta_v,
                    OutputItem::delta_q, OutputItem::sample_time_coarse};
  Encoded e = encode(o);
  expect_same(e, decode(e, o), 0.0, 0.0);  // float64: exact
  o.output.precision = OutputPrecision::fp1220;
  o.output.items = {OutputItem::sample_time_fine, OutputItem::acceleration, OutputItem::rate_of_turn};
  e = encode(o);
  const Collect c = decode(e, o);
  ASSERT_EQ(c.samples.size(), e.run.samples.size());
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    EXPECT_NEAR(c.samples[i].acc.z(), e.run.samples[i].acc.z(), 1.0 / (1 << 20));
    EXPECT_EQ(c.samples[i].status, 0u);  // no StatusWord sent
  }
}

TEST(Stream, MeanSamplingWritesTheIntegrationsIncrementsAndTheHrItems) {
  SimOptions o = busy_options(6.0);
  o.sensor.sampling = Sampling::mean;
  o.sensor.hr_delay_s = 0.003;
  o.output.precision = OutputPrecision::float64;
  o.output.items = {OutputItem::sample_time_fine, OutputItem::acceleration, OutputItem::rate_of_turn,
                    OutputItem::delta_q, OutputItem::delta_v, OutputItem::acceleration_hr,
                    OutputItem::rate_of_turn_hr};
  const Encoded e = encode(o);
  std::vector<xbus::Mtdata2Sample> got;
  xbus::FrameParser parser;
  parser.feed(std::span<const std::uint8_t>(e.bytes), [&](const xbus::Frame& f) {
    if (f.mid != xbus::mid::mtdata2) return;
    xbus::Mtdata2Sample m;
    ASSERT_TRUE(xbus::decode_mtdata2(f.payload, m));
    got.push_back(m);
  });
  ASSERT_EQ(got.size(), e.run.samples.size());
  bool hr_differs = false, dv_differs = false;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const SimSample& s = e.run.samples[i];
    ASSERT_EQ(*got[i].delta_q, s.delta_q) << i;  // float64: exact
    ASSERT_EQ(*got[i].delta_v, s.delta_v) << i;
    ASSERT_EQ(*got[i].acceleration_hr, s.acc_hr) << i;
    ASSERT_EQ(*got[i].rate_of_turn_hr, s.gyr_hr) << i;
    ASSERT_EQ(*got[i].acceleration, s.acc) << i;
    hr_differs |= s.acc_hr != s.acc;
    dv_differs |= s.delta_v != Eigen::Vector3d(s.acc / o.sensor.rate_hz);
  }
  EXPECT_TRUE(hr_differs);
  EXPECT_TRUE(dv_differs);
}

TEST(Stream, EdgesFollowTheFrameTheyAreTimedFrom) {
  SimOptions o = busy_options(20.0);
  o.output.frame_delay_us = 0.0;
  const Encoded e = encode(o);
  // Walk the stream: each ReedEdge's elapsed_us is less than one sample interval.
  Collect c = decode(e, o);
  std::size_t s = 0;
  for (const ReedEdge& edge : c.edges) {
    while (s + 1 < c.samples.size() && c.samples[s + 1].t_ns <= edge.t_ns) ++s;
    EXPECT_GE(edge.t_ns, c.samples[s].t_ns);
    EXPECT_LT(seconds_between(c.samples[s].t_ns, edge.t_ns), 0.01 + 1e-6);
  }
  // Bridge edges off: samples only.
  o.output.bridge_edges = false;
  const Encoded quiet = encode(o);
  const Collect q = decode(quiet, o);
  EXPECT_TRUE(q.edges.empty());
  EXPECT_EQ(q.samples.size(), quiet.run.samples.size());
}

}  // namespace
}  // namespace rimu::sim
