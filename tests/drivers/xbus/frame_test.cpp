// One-shot frame decoding, the frame writer and the negative vectors of peer-vectors.txt D.
#include <gtest/gtest.h>

#include "drivers/xbus/frame.hpp"
#include "drivers/xbus/frame_writer.hpp"
#include "tests/drivers/xbus/xbus_test_support.hpp"

namespace rimu::xbus {
namespace {

using test::Bytes;
using test::hex;

TEST(Frame, EveryPeerVectorFrameHasAValidChecksumAndItsDeclaredLength) {
  const auto vectors = test::peer_vectors();
  ASSERT_GE(vectors.size(), 30u) << "cannot read " << test::peer_vectors_path();
  std::size_t checked = 0;
  for (const auto& v : vectors) {
    ASSERT_EQ(v.bytes.size(), v.declared_size) << v.title;
    if (v.title.find("test_calculate_crc") != std::string::npos) continue;  // no CS by design
    Frame f;
    ASSERT_EQ(decode_frame(v.bytes, f), FrameError::none) << v.title;
    EXPECT_EQ(f.bytes.size(), v.bytes.size()) << v.title;
    EXPECT_EQ(f.bid, 0xFF);
    EXPECT_EQ(f.mid, v.bytes[2]);
    EXPECT_EQ(f.payload.size(), v.bytes[3]);
    ++checked;
  }
  EXPECT_EQ(checked, vectors.size() - 1);
}

TEST(Frame, FrameWithoutChecksumIsMissingChecksum) {
  // test_calculate_crc: the frame without its checksum; the checksum it needs is 0xD0.
  Frame f;
  EXPECT_EQ(decode_frame(hex("FA FF 31 00"), f), FrameError::missing_checksum);
  const Bytes payload;
  EXPECT_EQ(compute_checksum(0xFF, 0x31, payload), 0xD0);
}

TEST(Frame, SectionDStandardMessage) {
  Frame f;
  const Bytes bytes = hex("FA FF 00 03 0A 0B 0C DD");
  ASSERT_EQ(decode_frame(bytes, f), FrameError::none);
  EXPECT_EQ(f.mid, 0x00);
  EXPECT_EQ(Bytes(f.payload.begin(), f.payload.end()), hex("0A 0B 0C"));
  EXPECT_EQ(make_frame(0x00, hex("0A 0B 0C")), hex("FA FF 00 03 0A 0B 0C DD"));
}

TEST(Frame, SectionDNegativeCases) {
  Frame f;
  EXPECT_EQ(decode_frame(hex("F0 FF 00 00 01"), f), FrameError::invalid_preamble);
  EXPECT_EQ(decode_frame(hex("FA FF 00 00 02"), f), FrameError::invalid_checksum);
  EXPECT_EQ(decode_frame(hex("FA FF 00 00 01"), f), FrameError::none);  // 0x01 is valid
  EXPECT_EQ(decode_frame(hex("FA FF 00 FE 01"), f), FrameError::incomplete_payload);
  EXPECT_EQ(decode_frame(hex("FA FF 00 00"), f), FrameError::missing_checksum);
  EXPECT_EQ(decode_frame(hex("FA FF 00 FF 08 01"), f), FrameError::invalid_payload_length);
  EXPECT_EQ(decode_frame(hex("FA FF 00"), f), FrameError::incomplete_header);
  EXPECT_EQ(decode_frame(hex("FA FF 00 FF 08"), f), FrameError::incomplete_header);
  // 0x0800 is the largest accepted extended length: it is merely incomplete here.
  EXPECT_EQ(decode_frame(hex("FA FF 00 FF 08 00"), f), FrameError::incomplete_payload);
  EXPECT_STREQ(to_string(FrameError::invalid_payload_length), "invalid_payload_length");
}

TEST(FrameWriter, StandardLengthUpTo254ExtendedAbove) {
  for (std::size_t n : {0u, 1u, 253u, 254u, 255u, 256u, 1000u, 2048u}) {
    Bytes payload(n);
    for (std::size_t i = 0; i < n; ++i) payload[i] = static_cast<std::uint8_t>(i * 7 + 3);
    const Bytes frame = make_frame(0x36, payload);
    ASSERT_EQ(frame.size(), frame_size(n));
    if (n <= 254) {
      EXPECT_EQ(frame[3], n);
      EXPECT_EQ(frame.size(), n + 5);
    } else {
      EXPECT_EQ(frame[3], 0xFF);
      EXPECT_EQ(frame[4], n >> 8);
      EXPECT_EQ(frame[5], n & 0xFF);
      EXPECT_EQ(frame.size(), n + 7);
    }
    Frame f;
    ASSERT_EQ(decode_frame(frame, f), FrameError::none) << n;
    EXPECT_EQ(Bytes(f.payload.begin(), f.payload.end()), payload);
  }
}

TEST(FrameWriter, AppendsAndHonoursBid) {
  Bytes out = {0x11};
  append_frame(out, 0x31, {}, 0x01);
  EXPECT_EQ(out, hex("11 FA 01 31 00 CE"));
}

TEST(FrameWriter, RejectsPayloadBeyondExtendedLength) {
  Bytes out;
  const Bytes huge(0x10000);
  EXPECT_THROW(append_frame(out, 0x36, huge), std::length_error);
}

}  // namespace
}  // namespace rimu::xbus
