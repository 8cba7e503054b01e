// AxialStillness: standing revolutions that agree go on to the axial-bias filter; a slow
// motion about the axis that the motion detector took for standing does not.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/rm/axial_stillness.hpp"
#include "core/units.hpp"

namespace rimu {
namespace {

constexpr double kN = 0.007 * deg_to_rad;  // °/s/√Hz
constexpr double kSeg = 0.6;               // 4 segments of a 2.4 s revolution

// Feeds `revs` revolutions of segments from t, the axial rate `rate(t)` plus white noise;
// returns the confirmed blocks.
template <class Rate>
std::vector<AxialStillness::Block> feed(AxialStillness& s, std::mt19937_64& rng, double& t, int revs, Rate rate) {
  std::normal_distribution<double> n01;
  std::vector<AxialStillness::Block> out;
  for (int i = 0; i < revs * 4; ++i) {
    // ∫ rate over the segment (midpoint rule on 60 steps) plus the noise's integral, σ = N·√d.
    double integral = 0.0;
    for (int k = 0; k < 60; ++k) integral += rate(t + (k + 0.5) * kSeg / 60) * kSeg / 60;
    integral += kN * std::sqrt(kSeg) * n01(rng);
    if (auto b = s.add(integral, t, t + kSeg)) out.push_back(*b);
    t += kSeg;
  }
  return out;
}

TEST(AxialStillness, AStandstillPassesEveryRevolution) {
  AxialStillness s(kN, 4);
  std::mt19937_64 rng(11);
  double t = 100.0;
  const double bias = 20.0 / 3600.0 * deg_to_rad;  // 20 °/h
  const auto out = feed(s, rng, t, 100, [&](double) { return bias; });
  // The first agreement hands on two revolutions, the others one each; at 4σ the noise
  // refuses almost none.
  EXPECT_GE(out.size(), 97u);
  EXPECT_LE(s.refused(), 2);
  ASSERT_FALSE(out.empty());
  EXPECT_NEAR(out.front().duration, 8 * kSeg, 1e-9);
  double sum = 0.0, d = 0.0;
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_NEAR(out[i].duration, 4 * kSeg, 1e-9);
  for (const auto& b : out) {
    sum += b.rate * b.duration;
    d += b.duration;
  }
  EXPECT_GE(d, 97 * 4 * kSeg);
  // The mean of 230 s of noise at N: σ = N/√230 ≈ 1.7 °/h.
  EXPECT_NEAR(sum / d / deg_to_rad * 3600.0, 20.0, 6.0);
}

TEST(AxialStillness, ARoadThatRollsTheCarIsNotStanding) {
  AxialStillness s(kN, 4);
  std::mt19937_64 rng(12);
  double t = 0.0;
  // Road roll: ±0.5 °/s at 0.3–0.9 Hz, the way a cruising car rolls about a longitudinal axis.
  const double a = 0.5 * deg_to_rad;
  auto roll = [&](double x) {
    return a * (0.6 * std::sin(2 * std::numbers::pi * 0.31 * x) + 0.4 * std::sin(2 * std::numbers::pi * 0.87 * x + 1.0));
  };
  const auto out = feed(s, rng, t, 100, roll);
  // Two revolutions' means may agree by chance (±250 °/h, measured without the segment
  // test); their segments, 0.6 s each, do not.
  EXPECT_LE(out.size(), 1u) << "revolutions of road roll taken for standing";
  EXPECT_GE(s.refused(), 95);
}

TEST(AxialStillness, MotionAndGapsDropWhatIsPending) {
  AxialStillness s(kN, 4);
  std::mt19937_64 rng(13);
  double t = 0.0;
  auto zero = [](double) { return 0.0; };
  EXPECT_TRUE(feed(s, rng, t, 1, zero).empty()) << "the first revolution is the reference";
  s.interrupt();  // motion: the reference is dropped
  EXPECT_TRUE(feed(s, rng, t, 1, zero).empty());
  EXPECT_EQ(feed(s, rng, t, 1, zero).size(), 1u);
  // A gap: the next segment does not start where the last ended; the revolution restarts
  // and the reference goes.
  t += 5.0;
  EXPECT_TRUE(feed(s, rng, t, 1, zero).empty());
  EXPECT_EQ(feed(s, rng, t, 1, zero).size(), 1u);
  // Bad input drops too.
  EXPECT_FALSE(s.add(std::nan(""), t, t + kSeg));
  EXPECT_FALSE(s.add(0.0, t, t));
}

}  // namespace
}  // namespace rimu
