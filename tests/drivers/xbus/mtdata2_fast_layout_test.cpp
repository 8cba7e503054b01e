// The repeated-layout shortcut decodes exactly what decode_mtdata2() decodes, refuses every
// frame it was not taught or whose checksum fails, and its 16-byte helpers agree with plain
// byte arithmetic.
#include "drivers/xbus/mtdata2_fast_layout.hpp"

#include <gtest/gtest.h>

#include <random>

#include "drivers/xbus/bytes16.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {
namespace {

using Bytes = std::vector<std::uint8_t>;

enum class Items { all, no_counter, no_status, gyro_last };

/// An MTi-1-like frame with random values; `items` picks which items and in what order.
Bytes mti_frame(std::mt19937& rng, bool hr = false, Items items = Items::all) {
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  Mtdata2Writer w;
  const Eigen::Vector3d acc(u(rng), u(rng), u(rng));
  const Eigen::Vector3d gyr(u(rng), u(rng), u(rng));
  const auto counter = static_cast<std::uint16_t>(rng());
  const auto stf = static_cast<std::uint32_t>(rng());
  const auto status = static_cast<std::uint32_t>(rng());
  if (items != Items::no_counter) w.add_u16(xdi::packet_counter, counter);
  w.add_u32(xdi::sample_time_fine, stf);
  if (items == Items::gyro_last) {
    w.add_u32(xdi::status_word, status);
    w.add_vector(hr ? xdi::acceleration_hr : xdi::acceleration, acc);
    w.add_vector(hr ? xdi::rate_of_turn_hr : xdi::rate_of_turn, gyr);
  } else {
    w.add_vector(hr ? xdi::acceleration_hr : xdi::acceleration, acc);
    w.add_vector(hr ? xdi::rate_of_turn_hr : xdi::rate_of_turn, gyr);
    if (items != Items::no_status) w.add_u32(xdi::status_word, status);
  }
  Bytes out;
  w.append_frame_to(out);
  return out;
}

Frame frame_of(const Bytes& bytes) {
  Frame f;
  EXPECT_EQ(decode_frame(bytes, f), FrameError::none);
  return f;
}

/// Teaches `fast` the layout of `bytes`; false when it does not take it.
bool teach(Mtdata2FastLayout& fast, const Bytes& bytes) {
  const Frame f = frame_of(bytes);
  Mtdata2Sample s;
  if (!decode_mtdata2(f.payload, s)) return false;
  return fast.learn(f, s);
}

TEST(Mtdata2FastLayout, DecodesLikeTheFullDecoder) {
  for (bool hr : {false, true}) {
    for (Items items : {Items::all, Items::no_counter, Items::no_status, Items::gyro_last}) {
      std::mt19937 rng(hr ? 7 : 3);
      Mtdata2FastLayout fast;
      ASSERT_TRUE(teach(fast, mti_frame(rng, hr, items)));
      EXPECT_EQ(fast.has_counter(), items != Items::no_counter);
      for (int i = 0; i < 200; ++i) {
        const Bytes bytes = mti_frame(rng, hr, items);
        Mtdata2Sample full;
        ASSERT_TRUE(decode_mtdata2(frame_of(bytes).payload, full));
        ImuSample quick;
        quick.t_ns = 12'500'000'000;
        std::uint32_t stf = 0;
        ASSERT_TRUE(fast.decode(bytes, quick, stf));
        EXPECT_EQ(stf, *full.sample_time_fine);
        EXPECT_EQ(quick.acc, hr ? *full.acceleration_hr : *full.acceleration);
        EXPECT_EQ(quick.gyr, hr ? *full.rate_of_turn_hr : *full.rate_of_turn);
        EXPECT_EQ(quick.status, full.status_word.value_or(0));
        EXPECT_EQ(quick.counter, full.packet_counter.value_or(0));
        EXPECT_EQ(quick.t_ns, 12'500'000'000);  // left to the caller
      }
    }
  }
}

TEST(Mtdata2FastLayout, RefusesEveryChangedByteAndAnyOtherSize) {
  std::mt19937 rng(1);
  const Bytes bytes = mti_frame(rng);
  Mtdata2FastLayout fast;
  ASSERT_TRUE(teach(fast, bytes));
  // A changed header byte is another layout; a changed data byte breaks the checksum.
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    for (std::uint8_t flip : {0x01, 0x80, 0xFF}) {
      Bytes q = bytes;
      q[at] ^= flip;
      ImuSample out;
      std::uint32_t stf = 0;
      EXPECT_FALSE(fast.decode(q, out, stf)) << "byte " << at << " ^ " << int{flip};
    }
  }
  // The same layout with another checksum-valid content is accepted.
  Bytes other = mti_frame(rng);
  ImuSample out;
  std::uint32_t stf = 0;
  EXPECT_TRUE(fast.decode(other, out, stf));
  other.push_back(0);
  EXPECT_FALSE(fast.decode(other, out, stf));
  fast.reset();
  EXPECT_FALSE(fast.active());
  EXPECT_FALSE(fast.decode(bytes, out, stf));
}

TEST(Mtdata2FastLayout, DoesNotLearnWhatItDoesNotRead) {
  Mtdata2FastLayout fast;
  const auto frame_with = [](const Mtdata2Writer& w) {
    Bytes out;
    w.append_frame_to(out);
    return out;
  };
  Mtdata2Writer q;  // an item the fast path does not read
  q.add_u32(xdi::sample_time_fine, 5)
      .add_vector(xdi::acceleration, {1, 2, 3})
      .add_vector(xdi::rate_of_turn, {1, 2, 3})
      .add_vector4(xdi::quaternion, {1, 0, 0, 0});
  EXPECT_FALSE(teach(fast, frame_with(q)));
  EXPECT_FALSE(fast.active());
  Mtdata2Writer d;  // double precision is for the full path
  d.add_u32(xdi::sample_time_fine, 5)
      .add_vector(xdi::acceleration | 0x3, {1, 2, 3}, Precision::float64)
      .add_vector(xdi::rate_of_turn, {1, 2, 3});
  EXPECT_FALSE(teach(fast, frame_with(d)));
  Mtdata2Writer no_time;  // the ingest skips such frames: nothing to shortcut
  no_time.add_vector(xdi::acceleration, {1, 2, 3}).add_vector(xdi::rate_of_turn, {1, 2, 3});
  EXPECT_FALSE(teach(fast, frame_with(no_time)));
  Mtdata2Writer no_gyro;
  no_gyro.add_u32(xdi::sample_time_fine, 5).add_vector(xdi::acceleration, {1, 2, 3});
  EXPECT_FALSE(teach(fast, frame_with(no_gyro)));
  Mtdata2Writer twice;  // an item twice is no fixed layout
  twice.add_u32(xdi::sample_time_fine, 5)
      .add_u32(xdi::sample_time_fine, 6)
      .add_vector(xdi::acceleration, {1, 2, 3})
      .add_vector(xdi::rate_of_turn, {1, 2, 3});
  EXPECT_FALSE(teach(fast, frame_with(twice)));
  EXPECT_FALSE(fast.active());
}

TEST(Mtdata2FastLayout, ChecksBlockByBlockWithTheLastOneOverlapping) {
  std::mt19937 rng(5);
  for (Items items : {Items::all, Items::no_counter, Items::no_status}) {
    const Bytes bytes = mti_frame(rng, false, items);
    Mtdata2FastLayout fast;
    ASSERT_TRUE(teach(fast, bytes));
    EXPECT_EQ(fast.frame_size(), bytes.size());
    EXPECT_EQ(fast.block_count(), (bytes.size() + 15) / 16);
    // The compile-time and the run-time block count agree.
    const Bytes good = mti_frame(rng, false, items);
    EXPECT_TRUE(frame_matches<0>(fast.blocks(), fast.block_count(), good.size(), good.data()));
    if (fast.block_count() == 4) {
      EXPECT_TRUE(frame_matches<4>(fast.blocks(), 4, good.size(), good.data()));
    }
  }
}

TEST(Bytes16, TotalIsTheByteSumMod256) {
  std::mt19937 rng(11);
  for (int i = 0; i < 1000; ++i) {
    std::uint8_t b[16];
    unsigned sum = 0;
    for (std::uint8_t& x : b) {
      x = static_cast<std::uint8_t>(rng());
      sum += x;
    }
    if (i == 0) {
      for (std::uint8_t& x : b) x = 0xFF;  // the largest sums
      sum = 16 * 0xFF;
    }
    EXPECT_EQ(bytes16::total(bytes16::from_bytes(b)), static_cast<std::uint8_t>(sum));
  }
}

TEST(Bytes16, LoadsThreeBigEndianFloatsAsDoubles) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-2000.0f, 2000.0f);
  for (int i = 0; i < 200; ++i) {
    std::uint8_t b[16];
    float f[3];
    for (int k = 0; k < 3; ++k) {
      f[k] = i == 0 && k == 0 ? -0.0f : u(rng);
      store_be32(b + 4 * k, std::bit_cast<std::uint32_t>(f[k]));
    }
    for (int k = 12; k < 16; ++k) b[k] = static_cast<std::uint8_t>(rng());
    double out[3];
    bytes16::load_be_f32x3(b, out);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(out[k]),
                std::bit_cast<std::uint64_t>(static_cast<double>(f[k])));
    }
  }
}

}  // namespace
}  // namespace rimu::xbus
