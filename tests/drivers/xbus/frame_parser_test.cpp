// The incremental frame parser: vectors, counters, resync rule, chunking and corruption.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "drivers/xbus/frame_parser.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;
using test::SeenFrame;

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(FrameParser, FindsEveryPeerVectorFrameInOneConcatenatedStream) {
  const auto vectors = test::peer_vectors();
  Bytes stream;
  std::vector<std::size_t> offsets;
  for (const auto& v : vectors) {
    if (v.title.find("test_calculate_crc") != std::string::npos) continue;
    offsets.push_back(stream.size());
    stream.insert(stream.end(), v.bytes.begin(), v.bytes.end());
  }
  ASSERT_GE(offsets.size(), 30u);
  FrameParser parser;
  const auto seen = test::parse_all(stream, parser);
  ASSERT_EQ(seen.size(), offsets.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].offset, offsets[i]);
  EXPECT_EQ(parser.counters().frames, offsets.size());
  EXPECT_EQ(parser.counters().bytes_skipped, 0u);
  EXPECT_EQ(parser.counters().resyncs, 0u);
  EXPECT_EQ(parser.counters().bytes, stream.size());
}

TEST(FrameParser, SectionDInvalidPreambleIsSkipped) {
  FrameParser p;
  const auto seen = test::parse_all(hex("F0 FF 00 00 01"), p);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(p.counters().bytes_skipped, 5u);
  EXPECT_EQ(p.counters().resyncs, 1u);
  EXPECT_EQ(p.counters().bad_checksum, 0u);
}

TEST(FrameParser, SectionDInvalidChecksumIsCounted) {
  FrameParser p;
  const auto seen = test::parse_all(hex("FA FF 00 00 02"), p);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(p.counters().bad_checksum, 1u);
  EXPECT_EQ(p.counters().bytes_skipped, 5u);
  EXPECT_EQ(p.counters().resyncs, 1u);
}

TEST(FrameParser, SectionDIncompletePayloadIsHeldThenTruncated) {
  FrameParser p;
  std::vector<SeenFrame> seen;
  auto on = [&](const Frame& f) { seen.push_back(test::copy_frame(f)); };
  p.feed(hex("FA FF 00 FE 01"), on);
  EXPECT_EQ(p.pending(), 5u);
  EXPECT_EQ(p.counters().truncated, 0u);
  p.finish(on);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(p.pending(), 0u);
  EXPECT_EQ(p.counters().truncated, 1u);
  EXPECT_EQ(p.counters().bytes_skipped, 5u);
}

TEST(FrameParser, SectionDMissingChecksumIsHeldThenTruncated) {
  FrameParser p;
  std::vector<SeenFrame> seen;
  auto on = [&](const Frame& f) { seen.push_back(test::copy_frame(f)); };
  p.feed(hex("FA FF 00 00"), on);
  EXPECT_EQ(p.pending(), 4u);
  p.finish(on);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(p.counters().truncated, 1u);
}

TEST(FrameParser, SectionDExtendedLengthAboveMaximumIsOversize) {
  FrameParser p;  // default maximum 2048 = 0x0800
  const auto seen = test::parse_all(concat({hex("FA FF 00 FF 08 01"), Bytes(0x801 + 1, 0)}), p);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(p.counters().oversize, 1u);
  EXPECT_EQ(p.counters().bad_checksum, 0u);
}

TEST(FrameParser, ExtendedLengthAtMaximumIsAccepted) {
  const Bytes payload(2048, 0x5A);
  const Bytes frame = make_frame(0x36, payload);
  FrameParser p;
  const auto seen = test::parse_all(frame, p);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].payload, payload);
}

TEST(FrameParser, ConfigurableMaximumPayload) {
  FrameParser p(FrameParserOptions{16});
  const Bytes big = make_frame(0x10, Bytes(17, 1));
  const Bytes ok = make_frame(0x10, Bytes(16, 1));
  const auto seen = test::parse_all(concat({big, ok}), p);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].offset, big.size());
  EXPECT_EQ(p.counters().oversize, 1u);
}

TEST(FrameParser, TruncatedFrameDoesNotSwallowTheFrameBehindIt) {
  // A frame cut after 10 of its bytes, then a good one: the cut frame's length claims the
  // good frame's bytes, its checksum fails, and the search restarts after its 0xFA.
  const Bytes good = hex("FA FF 31 00 D0");
  const Bytes mt = test::section_line_bytes("RX MTData2");
  ASSERT_EQ(mt.size(), 54u);
  const Bytes cut(mt.begin(), mt.begin() + 10);
  const Bytes stream = concat({cut, good, mt});
  for (std::size_t chunk : {stream.size(), std::size_t{1}, std::size_t{3}, std::size_t{7}}) {
    FrameParser p;
    std::vector<SeenFrame> seen;
    auto on = [&](const Frame& f) { seen.push_back(test::copy_frame(f)); };
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      p.feed(std::span(stream).subspan(i, std::min(chunk, stream.size() - i)), on);
    }
    p.finish(on);
    ASSERT_EQ(seen.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(seen[0].offset, 10u);
    EXPECT_EQ(seen[0].mid, 0x31);
    EXPECT_EQ(seen[1].offset, 15u);
    EXPECT_EQ(seen[1].mid, 0x36);
    EXPECT_EQ(p.counters().bad_checksum, 1u);
    EXPECT_EQ(p.counters().bytes_skipped, 10u);
    EXPECT_EQ(p.counters().resyncs, 1u);
  }
}

TEST(FrameParser, FrameInsideTheBytesOfAFailedPendingCandidateIsFound) {
  // The first candidate (FA 00 00 30 ...) waits for 53 bytes that arrive in a later chunk;
  // within what it held back sit a complete frame and the start of another.
  const Bytes a = hex("FA FF 31 00 D0");
  const Bytes b = make_frame(0x42, hex("29"));
  const Bytes fake = hex("FA 00 00 30");
  const Bytes tail(60, 0x00);
  const Bytes stream = concat({fake, a, b, tail});
  FrameParser p;
  std::vector<SeenFrame> seen;
  auto on = [&](const Frame& f) { seen.push_back(test::copy_frame(f)); };
  p.feed(std::span(stream).first(fake.size() + a.size() + 2), on);  // ends inside b
  EXPECT_TRUE(seen.empty());
  p.feed(std::span(stream).subspan(fake.size() + a.size() + 2), on);
  p.finish(on);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].offset, 4u);
  EXPECT_EQ(seen[0].mid, 0x31);
  EXPECT_EQ(seen[1].offset, 9u);
  EXPECT_EQ(seen[1].mid, 0x42);
  EXPECT_EQ(p.counters().bad_checksum, 1u);
  EXPECT_EQ(p.counters().bytes_skipped, fake.size() + tail.size());
}

TEST(FrameParser, FinishEmitsCompleteFramesBehindATruncatedCandidate) {
  const Bytes stream = concat({hex("FA FF 36 40 01 02"), hex("FA FF 31 00 D0")});
  FrameParser p;
  const auto seen = test::parse_all(stream, p);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].offset, 6u);
  EXPECT_EQ(p.counters().truncated, 1u);
  EXPECT_EQ(p.counters().bytes_skipped, 6u);
}

TEST(FrameParser, StrayPreamblesBetweenFramesAreSkipped) {
  const Bytes stream = concat({hex("FA FA"), hex("FA FF 31 00 D0"), hex("00 FA"), hex("FA FF 11 00 F0")});
  FrameParser p;
  const auto seen = test::parse_all(stream, p);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].offset, 2u);
  EXPECT_EQ(seen[1].offset, 9u);
  EXPECT_EQ(p.counters().bytes_skipped, 4u);
  EXPECT_EQ(p.counters().resyncs, 2u);
}

TEST(FrameParser, OffsetsCountAcrossChunksAndResetForgetsEverything) {
  const Bytes f = hex("FA FF 31 00 D0");
  FrameParser p;
  std::vector<std::uint64_t> offsets;
  auto on = [&](const Frame& fr) { offsets.push_back(fr.offset); };
  p.feed(f, on);
  p.feed(std::span(f).first(2), on);
  p.feed(std::span(f).subspan(2), on);
  EXPECT_EQ(offsets, (std::vector<std::uint64_t>{0, 5}));
  EXPECT_EQ(p.offset(), 10u);
  p.feed(std::span(f).first(3), on);
  p.reset();
  EXPECT_EQ(p.pending(), 0u);
  EXPECT_EQ(p.counters().frames, 0u);
  p.feed(f, on);
  EXPECT_EQ(offsets.back(), 0u);
}

TEST(FrameParser, FrameSpansPointIntoTheChunkWhenWhole) {
  const Bytes stream = concat({hex("FA FF 31 00 D0"), hex("FA FF 42 01 21 9D")});
  FrameParser p;
  std::vector<const std::uint8_t*> starts;
  p.feed(stream, [&](const Frame& f) { starts.push_back(f.bytes.data()); });
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[0], stream.data());
  EXPECT_EQ(starts[1], stream.data() + 5);
}

TEST(FrameParser, ByteAccountingInvariantHolds) {
  const auto rs = test::random_stream(7, 300, true);
  FrameParser p;
  std::uint64_t frame_bytes = 0;
  auto on = [&](const Frame& f) { frame_bytes += f.bytes.size(); };
  p.feed(rs.bytes, on);
  EXPECT_EQ(frame_bytes + p.counters().bytes_skipped + p.pending(), p.counters().bytes);
  p.finish(on);
  EXPECT_EQ(frame_bytes + p.counters().bytes_skipped, p.counters().bytes);
}

// Property: random frames of every kind (with junk rich in preambles) cut into random chunks
// decode exactly as in one shot, with the same counters.
TEST(FrameParserProperty, ChunkingDoesNotChangeTheResult) {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const auto rs = test::random_stream(seed, 120, seed % 2 == 0);
    FrameParser one;
    const auto expected = test::parse_all(rs.bytes, one);
    if (seed % 2 == 1) {
      ASSERT_EQ(expected.size(), rs.frames.size()) << "seed " << seed;
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(expected[i].offset, rs.frames[i].first);
      }
    }
    std::mt19937 rng(seed * 7919);
    for (std::size_t max_chunk : {std::size_t{2}, std::size_t{64}, std::size_t{3000}}) {
      FrameParser chunked;
      const auto got = test::parse_chunked(rs.bytes, chunked, rng, max_chunk);
      ASSERT_EQ(got.size(), expected.size()) << "seed " << seed << " max_chunk " << max_chunk;
      EXPECT_TRUE(got == expected) << "seed " << seed;
      const auto& a = one.counters();
      const auto& b = chunked.counters();
      EXPECT_EQ(a.frames, b.frames);
      EXPECT_EQ(a.bad_checksum, b.bad_checksum);
      EXPECT_EQ(a.oversize, b.oversize);
      EXPECT_EQ(a.truncated, b.truncated);
      EXPECT_EQ(a.resyncs, b.resyncs);
      EXPECT_EQ(a.bytes_skipped, b.bytes_skipped);
    }
  }
}

// Property: after random bit flips and cut-out byte runs, every frame whose bytes were
// untouched is recovered, and every emitted frame passes its checksum.
TEST(FrameParserProperty, UntouchedFramesSurviveCorruption) {
  std::size_t untouched_total = 0;
  std::size_t recovered_total = 0;
  std::size_t shadowed_total = 0;
  std::size_t spurious_total = 0;
  for (std::uint32_t seed = 100; seed < 130; ++seed) {
    const auto rs = test::random_stream(seed, 150, false);
    std::mt19937 rng(seed);
    // Damage: per frame, with some probability flip a bit in it or cut a run out of it.
    std::vector<bool> keep(rs.bytes.size(), true);
    Bytes damaged_bytes = rs.bytes;
    std::vector<bool> touched(rs.frames.size(), false);
    std::bernoulli_distribution damage(0.3);
    std::bernoulli_distribution flip_or_cut(0.5);
    for (std::size_t i = 0; i < rs.frames.size(); ++i) {
      if (!damage(rng)) continue;
      touched[i] = true;
      const auto [at, size] = rs.frames[i];
      std::uniform_int_distribution<std::size_t> where(at, at + size - 1);
      if (flip_or_cut(rng)) {
        damaged_bytes[where(rng)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      } else {
        const std::size_t from = where(rng);
        const std::size_t len = std::min<std::size_t>(1 + rng() % 40, at + size - from);
        for (std::size_t k = from; k < from + len; ++k) keep[k] = false;
      }
    }
    // Build the damaged stream and map each untouched frame to its new offset.
    Bytes stream;
    std::vector<std::size_t> new_offset(rs.bytes.size() + 1);
    for (std::size_t k = 0; k < rs.bytes.size(); ++k) {
      new_offset[k] = stream.size();
      if (keep[k]) stream.push_back(damaged_bytes[k]);
    }
    std::map<std::size_t, std::size_t> untouched;  // new offset -> frame index
    for (std::size_t i = 0; i < rs.frames.size(); ++i) {
      if (!touched[i]) untouched[new_offset[rs.frames[i].first]] = i;
    }
    FrameParser p;
    const auto seen = test::parse_chunked(stream, p, rng, 500);
    std::set<std::size_t> found;
    std::vector<std::pair<std::size_t, std::size_t>> spurious;  // [begin, end) of others
    for (const auto& f : seen) {
      ASSERT_TRUE(f.checksum_ok) << "seed " << seed << " offset " << f.offset;
      const auto it = untouched.find(f.offset);
      if (it != untouched.end()) {
        const auto [at, size] = rs.frames[it->second];
        EXPECT_EQ(Bytes(rs.bytes.begin() + static_cast<long>(at), rs.bytes.begin() + static_cast<long>(at + size)),
                  make_frame(f.mid, f.payload, f.bid));
        found.insert(f.offset);
      } else {
        spurious.emplace_back(f.offset, f.offset + frame_size(f.payload.size()));
      }
    }
    spurious_total += spurious.size();
    for (const auto& [off, idx] : untouched) {
      ++untouched_total;
      if (found.count(off) != 0) {
        ++recovered_total;
        continue;
      }
      // The only admissible miss: a checksum-valid frame by chance overlapping this one.
      const bool shadowed = std::any_of(spurious.begin(), spurious.end(), [&](const auto& s) {
        return s.first < off + rs.frames[idx].second && off < s.second;
      });
      EXPECT_TRUE(shadowed) << "seed " << seed << ": untouched frame at " << off << " lost";
      shadowed_total += shadowed ? 1 : 0;
    }
  }
  EXPECT_GT(untouched_total, 2500u);
  EXPECT_LE(shadowed_total, untouched_total / 200) << "too many frames shadowed by chance";
  RecordProperty("untouched", static_cast<int>(untouched_total));
  RecordProperty("shadowed", static_cast<int>(shadowed_total));
  std::printf(
      "corruption property: %zu untouched frames, %zu recovered, %zu shadowed by %zu frames "
      "that pass their checksum by chance\n",
      untouched_total, recovered_total, shadowed_total, spurious_total);
}

}  // namespace
}  // namespace rimu::xbus
