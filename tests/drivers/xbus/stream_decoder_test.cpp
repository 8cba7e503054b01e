// The ingest stage: samples, edges, time unwrap, loss counting, rejects.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/messages.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/stream_decoder.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"
#include "tests/support/capturing_stream_sink.hpp"
#include "tests/support/mtdata2_frames.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;

using Recorder = rimu::test::CapturingStreamSink;

void append_sample(Bytes& out, std::uint16_t counter, std::uint32_t stf,
                   const Eigen::Vector3d& acc = {0.1, 0.2, 9.8},
                   const Eigen::Vector3d& gyr = {0.01, -0.02, 0.5}, std::uint32_t status = 0) {
  rimu::test::append_mti_sample(out, counter, stf, acc, gyr, status);
}

TEST(StreamDecoder, SampleFromThePeerMtiG710Frame) {
  Recorder r;
  StreamDecoder d(r);
  d.feed(test::section_line_bytes("RX MTData2"));
  ASSERT_EQ(r.samples.size(), 1u);
  const ImuSample& s = r.samples[0];
  EXPECT_EQ(s.t_ns, DeviceNs{4562336} * 100000);  // exact: ticks × 100 µs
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
  EXPECT_EQ(r.samples[0].t_ns, from_sample_time_fine(start));
  for (std::size_t i = 1; i < 6; ++i) {
    EXPECT_EQ(r.samples[i].t_ns - r.samples[i - 1].t_ns, 10'000'000) << i;
  }
  EXPECT_EQ(r.samples[5].t_ns, from_sample_time_fine(std::int64_t{start} + 500));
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
  EXPECT_EQ(r.samples[1].t_ns, 4'900'000'000);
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
  EXPECT_EQ(r.edges[0].t_ns, 1'002'800'000);  // 1 s + 300 µs + 2500 µs
  EXPECT_TRUE(r.edges[0].closed);
  EXPECT_EQ(r.edges[0].lost_before, 0u);
  EXPECT_EQ(r.edges[1].t_ns, 1'011'000'000);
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

TEST(StreamDecoder, ADeviceRestartIsNoLossOfSamplesOrEdges) {
  Bytes stream;
  append_sample(stream, 40000, 900000);
  append_bridge_edge_frame(stream, BridgeEdge{700, 1, 0});
  append_sample(stream, 40002, 900200);  // one sample lost before the restart
  append_bridge_edge_frame(stream, BridgeEdge{702, 0, 0});  // one edge lost
  append_sample(stream, 0, 300);  // restarted: SampleTimeFine and PacketCounter from 0
  append_bridge_edge_frame(stream, BridgeEdge{0, 1, 0});
  append_sample(stream, 1, 400);
  append_bridge_edge_frame(stream, BridgeEdge{1, 0, 0});
  append_sample(stream, 3, 600);  // and one lost after it
  Recorder r;
  StreamDecoder d(r);
  d.feed(stream);
  ASSERT_EQ(r.samples.size(), 5u);
  ASSERT_EQ(r.edges.size(), 4u);
  EXPECT_EQ(d.counters().time_regressions, 1u);
  EXPECT_EQ(d.counters().lost_samples, 2u);
  EXPECT_EQ(d.counters().lost_edges, 1u);
  EXPECT_EQ(r.edges[2].lost_before, 0u);
  EXPECT_EQ(r.edges[3].lost_before, 0u);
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
  EXPECT_EQ(r.samples[0].kind, SampleKind::high_rate);
  EXPECT_EQ(r.samples[0].t_ns, 2 * ns_per_second);
  EXPECT_EQ(d.counters().no_time, 1u);
  EXPECT_EQ(d.counters().no_motion, 2u);
  EXPECT_EQ(d.counters().mtdata2_errors, 1u);
  ASSERT_EQ(r.rejected.size(), 4u);
  EXPECT_EQ(r.rejected[0], "MTData2 without SampleTimeFine");
  EXPECT_EQ(r.rejected[1], "MTData2 without Acceleration");
  EXPECT_EQ(r.rejected[2], "MTData2 without RateOfTurn");
  EXPECT_NE(r.rejected[3].find("runs past"), std::string::npos);
}

TEST(StreamDecoder, EverySampleSaysWhichItemsItCameFromOnBothPaths) {
  // The first frame of a layout takes the general decoder, the rest the fast path: the kind
  // (HR point values or Acceleration/RateOfTurn) is the same on both.
  for (const bool hr : {true, false}) {
    Bytes stream;
    for (std::uint32_t k = 0; k < 4; ++k) {
      Mtdata2Writer w;
      w.add_u32(xdi::sample_time_fine, 100 * k)
          .add_vector(hr ? xdi::acceleration_hr : xdi::acceleration, Eigen::Vector3d(1, 2, 3))
          .add_vector(hr ? xdi::rate_of_turn_hr : xdi::rate_of_turn, Eigen::Vector3d(4, 5, 6));
      w.append_frame_to(stream);
    }
    Recorder r;
    StreamDecoder d(r);
    d.feed(stream);
    ASSERT_EQ(r.samples.size(), 4u);
    for (const ImuSample& s : r.samples) EXPECT_EQ(s.kind, hr ? SampleKind::high_rate : SampleKind::rates) << hr;
  }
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
    EXPECT_EQ(whole.samples[i].t_ns, bytewise.samples[i].t_ns);
    EXPECT_EQ(whole.samples[i].acc, bytewise.samples[i].acc);
  }
  EXPECT_EQ(whole.edges.size(), 5u);
  EXPECT_EQ(bytewise.edges.size(), 5u);
  EXPECT_EQ(whole.messages, (std::vector<std::uint8_t>{0x30, 0x31}));
  EXPECT_EQ(bytewise.messages, whole.messages);
  EXPECT_EQ(a.frame_counters().frames, b.frame_counters().frames);
  EXPECT_EQ(a.counters().messages, 2u);
}

/// The decoder as it reads without any shortcut: every frame through decode_frame() and
/// decode_mtdata2(), one at a time, with the documented rules.
struct Reference {
  std::vector<ImuSample> samples;
  std::vector<ReedEdge> edges;
  std::vector<std::uint8_t> messages;
  std::uint64_t lost = 0;

  explicit Reference(const Bytes& stream) {
    FrameParser parser;
    SampleSequence seq;
    std::optional<std::uint16_t> last_seq;
    const auto on_frame = [&](const Frame& f) {
      if (f.mid == mtdata2_mid) {
        Mtdata2Sample m;
        if (!decode_mtdata2(f.payload, m)) return;
        const DeviceNs t = m.sample_time_fine ? seq.note_time(*m.sample_time_fine) : 0;
        if (m.packet_counter) seq.note_counter(*m.packet_counter);
        if (!m.sample_time_fine) return;
        const auto& acc = m.acceleration_hr ? m.acceleration_hr : m.acceleration;
        const auto& gyr = m.rate_of_turn_hr ? m.rate_of_turn_hr : m.rate_of_turn;
        if (!acc || !gyr) return;
        ImuSample s;
        s.t_ns = t;
        s.acc = *acc;
        s.gyr = *gyr;
        s.status = m.status_word ? *m.status_word : m.status_byte.value_or(0);
        s.counter = m.packet_counter.value_or(0);
        samples.push_back(s);
      } else if (f.mid == default_bridge_mid) {
        const Expected<BridgeEdge> e = decode_bridge_edge(f.payload);
        if (!e || e->level > 1 || (last_seq && *last_seq == e->seq)) return;
        last_seq = e->seq;
        if (!seq.have_time) return;
        edges.push_back(ReedEdge{seq.last_t_ns + DeviceNs{e->elapsed_us} * 1000, e->level == 1, 0});
      } else {
        messages.push_back(f.mid);
      }
    };
    parser.feed(stream, on_frame);
    parser.finish(on_frame);
    lost = seq.lost_samples;
  }
};

TEST(StreamDecoder, TheFastPathDecodesExactlyWhatFrameByFrameDecodingGives) {
  // Runs of frames in one layout, switches of layout (items, HR, precision), other frames,
  // bridge edges, garbage, flipped bits and cut-out bytes; fed in random chunks.
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    Bytes stream;
    std::uint16_t counter = 0;
    std::uint32_t stf = 0xFFFF0000u;  // wraps inside the stream
    std::uint16_t edge_seq = 0;
    int layout = 0;
    for (int i = 0; i < 600; ++i) {
      if (rng() % 40 == 0) layout = static_cast<int>(rng() % 4);
      Mtdata2Writer w;
      w.add_u16(xdi::packet_counter, counter++);
      if (rng() % 100 == 0) ++counter;  // a lost sample
      w.add_u32(xdi::sample_time_fine, stf += 100);
      const Eigen::Vector3d acc(u(rng), u(rng), u(rng)), gyr(u(rng), u(rng), u(rng));
      if (layout == 0) {
        w.add_vector(xdi::acceleration, acc).add_vector(xdi::rate_of_turn, gyr);
        w.add_u32(xdi::status_word, static_cast<std::uint32_t>(rng()));
      } else if (layout == 1) {
        w.add_vector(xdi::acceleration_hr, acc).add_vector(xdi::rate_of_turn_hr, gyr);
      } else if (layout == 2) {
        w.add_vector(xdi::acceleration | 0x3, acc, Precision::float64);
        w.add_vector(xdi::rate_of_turn | 0x3, gyr, Precision::float64);
      } else {
        w.add_u32(xdi::status_word, 1).add_vector(xdi::rate_of_turn, gyr);
        w.add_vector(xdi::acceleration, acc);
      }
      w.append_frame_to(stream);
      const unsigned r = rng() % 50;
      if (r == 0) {
        append_bridge_edge_frame(stream, BridgeEdge{edge_seq++, static_cast<std::uint8_t>(i & 1), 700});
      } else if (r == 1) {
        const Bytes ack = make_ack(mid::go_to_config);
        stream.insert(stream.end(), ack.begin(), ack.end());
      } else if (r == 2) {
        for (int k = 0; k < 7; ++k) stream.push_back(static_cast<std::uint8_t>(rng()));
      } else if (r == 3) {
        stream.push_back(preamble);
      }
    }
    for (int k = 0; k < 25; ++k) {  // damage
      const std::size_t at = rng() % stream.size();
      if (k % 2 == 0) {
        stream[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      } else {
        stream.erase(stream.begin() + static_cast<std::ptrdiff_t>(at),
                     stream.begin() + static_cast<std::ptrdiff_t>(std::min(stream.size(), at + rng() % 30)));
      }
    }
    const Reference ref(stream);
    Recorder got;
    StreamDecoder decoder(got);
    for (std::size_t pos = 0; pos < stream.size();) {
      const std::size_t n = std::min<std::size_t>(stream.size() - pos, 1 + rng() % (seed % 3 == 0 ? 7 : 400));
      decoder.feed(std::span(stream.data() + pos, n));
      pos += n;
    }
    decoder.finish();
    ASSERT_EQ(got.samples.size(), ref.samples.size()) << "seed " << seed;
    for (std::size_t i = 0; i < ref.samples.size(); ++i) {
      ASSERT_EQ(got.samples[i].t_ns, ref.samples[i].t_ns) << "seed " << seed << " sample " << i;
      ASSERT_EQ(got.samples[i].acc, ref.samples[i].acc) << "seed " << seed << " sample " << i;
      ASSERT_EQ(got.samples[i].gyr, ref.samples[i].gyr) << "seed " << seed << " sample " << i;
      ASSERT_EQ(got.samples[i].status, ref.samples[i].status) << "seed " << seed << " sample " << i;
      ASSERT_EQ(got.samples[i].counter, ref.samples[i].counter) << "seed " << seed << " sample " << i;
    }
    ASSERT_EQ(got.edges.size(), ref.edges.size()) << "seed " << seed;
    for (std::size_t i = 0; i < ref.edges.size(); ++i) {
      EXPECT_EQ(got.edges[i].t_ns, ref.edges[i].t_ns) << "seed " << seed;
      EXPECT_EQ(got.edges[i].closed, ref.edges[i].closed) << "seed " << seed;
    }
    EXPECT_EQ(got.messages, ref.messages) << "seed " << seed;
    EXPECT_EQ(decoder.counters().lost_samples, ref.lost) << "seed " << seed;
    EXPECT_EQ(decoder.counters().samples, ref.samples.size());
    // The framing counters are those of a parser fed the whole stream at once.
    FrameParser one;
    one.feed(stream, [](const Frame&) {});
    one.finish([](const Frame&) {});
    EXPECT_EQ(decoder.frame_counters().frames, one.counters().frames) << "seed " << seed;
    EXPECT_EQ(decoder.frame_counters().bytes, one.counters().bytes) << "seed " << seed;
    EXPECT_EQ(decoder.frame_counters().bytes_skipped, one.counters().bytes_skipped) << "seed " << seed;
    EXPECT_EQ(decoder.frame_counters().bad_checksum, one.counters().bad_checksum) << "seed " << seed;
    EXPECT_EQ(decoder.frame_counters().resyncs, one.counters().resyncs) << "seed " << seed;
  }
}

}  // namespace
}  // namespace rimu::xbus
