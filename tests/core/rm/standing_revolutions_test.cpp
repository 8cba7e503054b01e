// What counts as standing for the fits against normal gravity: whole revolutions that agree
// with the one before and with the standstill's reference, handed on in blocks of 10 s.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rm/standing_revolutions.hpp"

namespace rimu {
namespace {

constexpr double kNoise = 1.1767980e-3;  // MTi-1: 120 µg/√Hz [m/s²/√Hz]
constexpr double kSegment = 0.6;         // [s], four segments a revolution

/// A segment's mean at rest: gravity plus the white noise of a 0.6 s mean.
Eigen::Vector3d at_rest(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, kNoise / std::sqrt(kSegment));
  return {0.02 + n(rng), -0.01 + n(rng), 9.81 + n(rng)};
}

TEST(StandingRevolutions, HandsOnAgreeingRevolutionsInBlocksOfTenSeconds) {
  std::mt19937_64 rng(3);
  StandingRevolutions r(4, kNoise);
  std::vector<StandingRevolutions::Block> blocks;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < 200; ++k) {  // 120 s standing
    const Eigen::Vector3d m = at_rest(rng);
    sum += m * kSegment;
    if (const auto b = r.add(m, kSegment)) blocks.push_back(*b);
  }
  // White noise alone: every revolution agrees (6σ), and the first block comes after five
  // revolutions (12 s, the first 10 s together), the next ones every five.
  EXPECT_EQ(r.disagreed(), 0);
  ASSERT_EQ(blocks.size(), 10u);
  double duration = 0.0;
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  for (const auto& b : blocks) {
    EXPECT_GE(b.duration, StandingRevolutions::hold_s);
    EXPECT_EQ(b.segments % 4, 0);
    duration += b.duration;
    integral += b.integral;
  }
  EXPECT_NEAR(duration, 120.0, 1e-9);
  EXPECT_TRUE(integral.isApprox(sum, 1e-12)) << "nothing lost, nothing counted twice";
}

TEST(StandingRevolutions, RefusesWhatMovesWithinAStandstill) {
  std::mt19937_64 rng(4);
  // A jolt of 50 mg in one segment: its revolution disagrees with the standstill's
  // reference, and the standstill gives nothing more until the vehicle has moved.
  StandingRevolutions jolt(4, kNoise);
  int blocks = 0;
  for (int k = 0; k < 100; ++k) {
    Eigen::Vector3d m = at_rest(rng);
    if (k == 41) m.x() += 0.5;
    if (jolt.add(m, kSegment)) ++blocks;
  }
  EXPECT_EQ(jolt.disagreed(), 1);
  EXPECT_EQ(blocks, 2) << "the two blocks before the jolt (24 s)";
  jolt.end_standstill();
  for (int k = 0; k < 20; ++k)
    if (jolt.add(at_rest(rng), kSegment)) ++blocks;
  EXPECT_EQ(blocks, 3) << "the next standstill has its own reference";

  // A steady drift (a smooth start from rest): successive revolutions agree, the reference
  // does not.
  StandingRevolutions start(4, kNoise);
  int early = 0, late = 0;
  for (int k = 0; k < 20; ++k)
    if (start.add(at_rest(rng), kSegment)) ++early;
  EXPECT_EQ(early, 1);
  for (int k = 0; k < 60; ++k) {
    Eigen::Vector3d m = at_rest(rng);
    m.x() += 0.3;
    if (start.add(m, kSegment)) ++late;
  }
  EXPECT_EQ(late, 0);
  EXPECT_EQ(start.disagreed(), 1);

  // A standstill shorter than 10 s gives nothing; the owner can close one; bad input and
  // an interruption drop the revolution so far.
  StandingRevolutions s(4, kNoise);
  for (int k = 0; k < 16; ++k) EXPECT_FALSE(s.add(at_rest(rng), kSegment));
  s.close();
  for (int k = 0; k < 40; ++k) EXPECT_FALSE(s.add(at_rest(rng), kSegment));
  s.end_standstill();
  EXPECT_FALSE(s.add({NAN, 0.0, 9.81}, kSegment));
  EXPECT_FALSE(s.add(at_rest(rng), -1.0));
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(s.add(at_rest(rng), kSegment));
  s.interrupt();
  int n = 0;
  for (int k = 0; k < 20; ++k)
    if (s.add(at_rest(rng), kSegment)) n = k + 1;
  EXPECT_EQ(n, 20) << "five whole revolutions after the interruption";
  EXPECT_EQ(s.disagreed(), 0);
}

}  // namespace
}  // namespace rimu
