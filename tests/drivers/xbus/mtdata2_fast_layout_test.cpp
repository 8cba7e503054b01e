// The repeated-layout shortcut decodes exactly what decode_mtdata2() decodes, and refuses
// whatever it was not taught.
#include "drivers/xbus/mtdata2_fast_layout.hpp"

#include <gtest/gtest.h>

#include <random>

#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::xbus {
namespace {

std::vector<std::uint8_t> mti_payload(std::mt19937& rng, bool hr = false) {
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  Mtdata2Writer w;
  w.add_u16(xdi::packet_counter, static_cast<std::uint16_t>(rng()));
  w.add_u32(xdi::sample_time_fine, static_cast<std::uint32_t>(rng()));
  w.add_vector(hr ? xdi::acceleration_hr : xdi::acceleration, {u(rng), u(rng), u(rng)});
  w.add_vector(hr ? xdi::rate_of_turn_hr : xdi::rate_of_turn, {u(rng), u(rng), u(rng)});
  w.add_u32(xdi::status_word, static_cast<std::uint32_t>(rng()));
  return {w.payload().begin(), w.payload().end()};
}

void expect_same(const Mtdata2Sample& a, const Mtdata2Sample& b) {
  EXPECT_EQ(a.packet_counter, b.packet_counter);
  EXPECT_EQ(a.sample_time_fine, b.sample_time_fine);
  EXPECT_EQ(a.status_word, b.status_word);
  EXPECT_EQ(a.acceleration, b.acceleration);
  EXPECT_EQ(a.acceleration_hr, b.acceleration_hr);
  EXPECT_EQ(a.rate_of_turn, b.rate_of_turn);
  EXPECT_EQ(a.rate_of_turn_hr, b.rate_of_turn_hr);
}

TEST(Mtdata2FastLayout, DecodesLikeTheFullDecoder) {
  for (bool hr : {false, true}) {
    std::mt19937 rng(hr ? 7 : 3);
    Mtdata2FastLayout fast;
    Mtdata2Sample taught;
    const std::vector<std::uint8_t> first = mti_payload(rng, hr);
    ASSERT_TRUE(decode_mtdata2(first, taught));
    ASSERT_TRUE(fast.learn(first, taught));
    for (int i = 0; i < 200; ++i) {
      const std::vector<std::uint8_t> p = mti_payload(rng, hr);
      Mtdata2Sample full, quick = taught;
      ASSERT_TRUE(decode_mtdata2(p, full));
      ASSERT_TRUE(fast.decode(p, quick));
      expect_same(quick, full);
    }
  }
}

TEST(Mtdata2FastLayout, RefusesAnyOtherLayout) {
  std::mt19937 rng(1);
  const std::vector<std::uint8_t> p = mti_payload(rng);
  Mtdata2Sample s;
  ASSERT_TRUE(decode_mtdata2(p, s));
  Mtdata2FastLayout fast;
  ASSERT_TRUE(fast.learn(p, s));
  // Every header byte matters: a changed XDI, precision or size is not this layout.
  for (std::size_t at : {0u, 1u, 2u, 5u, 6u, 7u, 12u, 13u, 14u}) {
    std::vector<std::uint8_t> q = p;
    q[at] ^= 0x01;
    Mtdata2Sample out = s;
    EXPECT_FALSE(fast.decode(q, out)) << at;
  }
  std::vector<std::uint8_t> longer = p;
  longer.push_back(0);
  EXPECT_FALSE(fast.decode(longer, s));
  fast.reset();
  EXPECT_FALSE(fast.decode(p, s));
}

TEST(Mtdata2FastLayout, DoesNotLearnItemsItDoesNotRead) {
  Mtdata2Writer w;
  w.add_u32(xdi::sample_time_fine, 5);
  w.add_vector(xdi::acceleration, {1, 2, 3});
  w.add_vector(xdi::rate_of_turn, {1, 2, 3});
  w.add_vector4(xdi::quaternion, {1, 0, 0, 0});
  Mtdata2Sample s;
  ASSERT_TRUE(decode_mtdata2(w.payload(), s));
  Mtdata2FastLayout fast;
  EXPECT_FALSE(fast.learn(w.payload(), s));
  EXPECT_FALSE(fast.active());
  // A double-precision Acceleration is decoded by the full path only.
  Mtdata2Writer d;
  d.add_u32(xdi::sample_time_fine, 5);
  d.add_vector(xdi::acceleration | 0x3, {1, 2, 3}, Precision::float64);
  d.add_vector(xdi::rate_of_turn, {1, 2, 3});
  ASSERT_TRUE(decode_mtdata2(d.payload(), s));
  EXPECT_FALSE(fast.learn(d.payload(), s));
}

}  // namespace
}  // namespace rimu::xbus
