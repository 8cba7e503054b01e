// The ingest stage: samples, edges, time unwrap, loss counting, rejects.
#include <gtest/gtest.h>

#include <string>

#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/stream_decoder.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;

struct Recorder : StreamSink {
  std::vector<ImuSample> samples;
  std::vector<ReedEdge> edges;
  std::vector<std::uint8_t> messages;
  std::vector<std::string> rejected;
  void on_sample(const ImuSample& s) override { samples.push_back(s); }
  void on_edge(const ReedEdge& e) override { edges.push_back(e); }
  void on_message(const Frame& f) override { messages.push_back(f.mid); }
  void on_rejected(const Frame&, std::string_view reason) override {
    rejected.emplace_back(reason);
  }
};

void append_sample(Bytes& out, std::uint16_t counter, std::uint32_t stf,
                   const Eigen::Vector3d& acc = {0.1, 0.2, 9.8},
                   const Eigen::Vector3d& gyr = {0.01, -0.02, 0.5}, std::uint32_t status = 0) {
  Mtdata2Writer w;
  w.add_u16(xdi::packet_counter, counter)
      .add_u32(xdi::sample_time_fine, stf)
      .add_vector(xdi::acceleration, acc)
      .add_vector(xdi::rate_of_turn, gyr)
      .add_u32(xdi::status_word, status);
  w.append_frame_to(out);
}

TEST(StreamDecoder, SampleFromThePeerMtiG710Frame) {
  Recorder r;
  StreamDecoder d(r);
  d.feed(test::section_line_bytes("RX MTData2"));
  ASSERT_EQ(r.samples.size(), 1u);
  const ImuSample& s = r.samples[0];
  EXPECT_DOUBLE_EQ(s.t, 4562336 / 10000.0);
  EXPECT_NEAR(s.acc.z(), 9.795761108, 1e-9);
  EXPECT_NEAR(s.gyr.x(), -0.005199015, 1e-9);
  EXPECT_EQ(s.status, 0x81u);
  EXPECT_EQ(s.counter, 57285);
  EXPECT_EQ(d.counters().samples, 1u);
}

TEST(StreamDecoder, SampleTimeFineWrapMidStreamKeepsTimeIncreasing) {
  Bytes stream;
  const std::uint32_t start = 0xFFFFFFFFu - 250;  // wraps after the 3rd sample
  for (std::uint32_t i = 0; i < 6; ++i) append_sample(stream, static_cast<std::uint16_t>(i), start + 100 * i);
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 6u);
  EXPECT_DOUBLE_EQ(r.samples[0].t, start / 10000.0);
  for (std::size_t i = 1; i < 6; ++i) {
    EXPECT_NEAR(r.samples[i].t - r.samples[i - 1].t, 0.01, 1e-9) << i;
  }
  EXPECT_DOUBLE_EQ(r.samples[5].t, (static_cast<double>(start) + 500.0) / 10000.0);
  EXPECT_EQ(d.counters().time_wraps, 1u);
  EXPECT_EQ(d.counters().time_regressions, 0u);
}

TEST(StreamDecoder, SmallBackwardStepIsARegressionNotAWrap) {
  Bytes stream;
  append_sample(stream, 0, 50000);
  append_sample(stream, 1, 49000);
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(r.samples[1].t, 4.9);
  EXPECT_EQ(d.counters().time_wraps, 0u);
  EXPECT_EQ(d.counters().time_regressions, 1u);
}

TEST(StreamDecoder, BridgeEdgeTimeIsLastSamplePlusDelayPlusElapsed) {
  Bytes stream;
  append_sample(stream, 0, 10000);  // t = 1 s
  append_bridge_edge_frame(stream, BridgeEdge{5, 1, 2500});
  append_sample(stream, 1, 10100);
  append_bridge_edge_frame(stream, BridgeEdge{6, 0, 700});
  Recorder r;
  StreamDecoderOptions o;
  o.frame_delay_us = 300.0;
  StreamDecoder d(r, o);
  d.feed(stream);
  ASSERT_EQ(r.edges.size(), 2u);
  EXPECT_NEAR(r.edges[0].t, 1.0 + 300e-6 + 2500e-6, 1e-12);
  EXPECT_TRUE(r.edges[0].closed);
  EXPECT_EQ(r.edges[0].lost_before, 0u);
  EXPECT_NEAR(r.edges[1].t, 1.01 + 300e-6 + 700e-6, 1e-12);
  EXPECT_FALSE(r.edges[1].closed);
  EXPECT_EQ(d.counters().edges, 2u);
}

TEST(StreamDecoder, SeqGapsGiveLostBeforeAcrossTheWrap) {
  Bytes stream;
  append_sample(stream, 0, 10000);
  append_bridge_edge_frame(stream, BridgeEdge{65533, 1, 0});
  append_bridge_edge_frame(stream, BridgeEdge{65534, 0, 10});
  append_bridge_edge_frame(stream, BridgeEdge{1, 1, 20});  // 65535 and 0 lost
  append_bridge_edge_frame(stream, BridgeEdge{2, 0, 30});
  append_bridge_edge_frame(stream, BridgeEdge{2, 0, 30});  // repeated: rejected
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.edges.size(), 4u);
  EXPECT_EQ(r.edges[0].lost_before, 0u);
  EXPECT_EQ(r.edges[1].lost_before, 0u);
  EXPECT_EQ(r.edges[2].lost_before, 2u);
  EXPECT_EQ(r.edges[3].lost_before, 0u);
  EXPECT_EQ(d.counters().lost_edges, 2u);
  EXPECT_EQ(d.counters().bad_edges, 1u);
}

TEST(StreamDecoder, ConfigurableBridgeMid) {
  Bytes stream;
  append_sample(stream, 0, 10000);
  append_bridge_edge_frame(stream, BridgeEdge{1, 1, 0}, 0xF1);  // now an ordinary message
  append_bridge_edge_frame(stream, BridgeEdge{2, 1, 0}, 0xE7);
  Recorder r;
  StreamDecoderOptions o;
  o.bridge_mid = 0xE7;
  StreamDecoder d(r, o);
  d.feed(stream);
  ASSERT_EQ(r.edges.size(), 1u);
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(r.messages[0], 0xF1);
}

TEST(StreamDecoder, BadBridgeFramesAreRejectedWithAReason) {
  Bytes stream;
  append_bridge_edge_frame(stream, BridgeEdge{1, 1, 0});  // before any time
  append_sample(stream, 0, 10000);
  append_frame(stream, 0xF1, hex("00 02 01 00 00 00"));  // 6 bytes
  append_bridge_edge_frame(stream, BridgeEdge{3, 2, 0});  // level 2
  append_bridge_edge_frame(stream, BridgeEdge{4, 0, 0});
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_EQ(r.edges[0].lost_before, 2u);  // seq 2 (bad payload) and 3 (bad level) not counted
  EXPECT_EQ(d.counters().edges_without_time, 1u);
  EXPECT_EQ(d.counters().bad_edges, 2u);
  ASSERT_EQ(r.rejected.size(), 3u);
  EXPECT_NE(r.rejected[0].find("before any MTData2"), std::string::npos);
  EXPECT_NE(r.rejected[1].find("expected 7"), std::string::npos);
  EXPECT_NE(r.rejected[2].find("level"), std::string::npos);
}

TEST(StreamDecoder, PacketCounterGapsAcrossTheWrapAreLostSamples) {
  Bytes stream;
  std::uint32_t stf = 1000;
  for (std::uint16_t c : {65533, 65534, 65535, 0, 3, 4}) {  // 1, 2 missing
    append_sample(stream, c, stf);
    stf += 100;
  }
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 6u);
  EXPECT_EQ(r.samples[3].counter, 0);
  EXPECT_EQ(d.counters().lost_samples, 2u);
}

TEST(StreamDecoder, HrVariantsArePreferredAndMissingDataIsSkippedWithAReason) {
  Bytes stream;
  Mtdata2Writer w;
  w.add_u32(xdi::sample_time_fine, 20000)
      .add_vector(xdi::acceleration, Eigen::Vector3d(1, 1, 1))
      .add_vector(xdi::acceleration_hr, Eigen::Vector3d(2, 2, 2))
      .add_vector(xdi::rate_of_turn_hr, Eigen::Vector3d(3, 3, 3), Precision::fp1220)
      .add_u8(xdi::status_byte, 0x21);
  w.append_frame_to(stream);
  w.clear();
  w.add_u16(xdi::packet_counter, 1).add_vector(xdi::acceleration, Eigen::Vector3d::Ones());
  w.append_frame_to(stream);  // no time
  w.clear();
  w.add_u32(xdi::sample_time_fine, 20100).add_vector(xdi::rate_of_turn, Eigen::Vector3d::Ones());
  w.append_frame_to(stream);  // no acceleration
  w.clear();
  w.add_u32(xdi::sample_time_fine, 20200).add_vector(xdi::acceleration, Eigen::Vector3d::Ones());
  w.append_frame_to(stream);  // no rate of turn
  append_frame(stream, 0x36, hex("40 20 0C 00"));  // overrun
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].acc, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(r.samples[0].gyr, Eigen::Vector3d(3, 3, 3));
  EXPECT_EQ(r.samples[0].status, 0x21u);
  EXPECT_DOUBLE_EQ(r.samples[0].t, 2.0);
  EXPECT_EQ(d.counters().no_time, 1u);
  EXPECT_EQ(d.counters().no_motion, 2u);
  EXPECT_EQ(d.counters().mtdata2_errors, 1u);
  ASSERT_EQ(r.rejected.size(), 4u);
  EXPECT_EQ(r.rejected[0], "MTData2 without SampleTimeFine");
  EXPECT_EQ(r.rejected[1], "MTData2 without Acceleration");
  EXPECT_EQ(r.rejected[2], "MTData2 without RateOfTurn");
  EXPECT_NE(r.rejected[3].find("runs past"), std::string::npos);
}

TEST(StreamDecoder, OtherFramesPassThroughAndChunkingDoesNotMatter) {
  Bytes stream = make_go_to_config();
  for (std::uint16_t i = 0; i < 50; ++i) {
    append_sample(stream, i, 1000u + 100u * i);
    if (i % 10 == 3) append_bridge_edge_frame(stream, BridgeEdge{static_cast<std::uint16_t>(i), 1, i});
  }
  const Bytes ack = make_ack(mid::go_to_config);
  stream.insert(stream.end(), ack.begin(), ack.end());
  Recorder whole;
  StreamDecoder a(whole);
  a.feed(stream);
  a.finish();
  Recorder bytewise;
  StreamDecoder b(bytewise);
  for (std::uint8_t byte : stream) b.feed(std::span(&byte, 1));
  b.finish();
  ASSERT_EQ(whole.samples.size(), 50u);
  ASSERT_EQ(bytewise.samples.size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(whole.samples[i].t, bytewise.samples[i].t);
    EXPECT_EQ(whole.samples[i].acc, bytewise.samples[i].acc);
  }
  EXPECT_EQ(whole.edges.size(), 5u);
  EXPECT_EQ(bytewise.edges.size(), 5u);
  EXPECT_EQ(whole.messages, (std::vector<std::uint8_t>{0x30, 0x31}));
  EXPECT_EQ(bytewise.messages, whole.messages);
  EXPECT_EQ(a.frame_counters().frames, b.frame_counters().frames);
  EXPECT_EQ(a.counters().messages, 2u);
}

}  // namespace
}  // namespace rimu::xbus
