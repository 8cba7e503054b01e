#include "core/rm/control_point_tracker.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "core/units.hpp"

namespace rimu {
namespace {

constexpr double kQ = std::numbers::pi / 2;  // 90°
constexpr double kW = 4.0 * deg_to_rad;  // closure width
using Kind = TrackDecision::Kind;

struct Fixture {
  RmOptions o;
  MagnetCalibration mag{4, false};
  ControlPointTracker trk{o, mag};
  double t = 0.0;
  TrackDecision at(double angle, double width = kW) {
    t += 0.1;
    return trk.on_closure({t, angle, width});
  }
};

TEST(ControlPointTracker, StartFromRestCountsUpAndWraps) {
  Fixture f;
  f.trk.start_from_rest(0.0);
  auto d = f.at(1.0 * kQ);
  EXPECT_EQ(d.kind, Kind::acquired);
  EXPECT_EQ(d.magnet, 1);
  for (int k = 2; k <= 9; ++k) {
    d = f.at(k * kQ * 1.01);  // 1 % axial scale error: still nearest magnet
    ASSERT_EQ(d.kind, Kind::accepted);
    EXPECT_EQ(d.magnet, k % 4);
    EXPECT_EQ(d.steps, 1);
    EXPECT_NEAR(d.known, kQ, 1e-12);
  }
  EXPECT_EQ(f.trk.position(), 9);
  EXPECT_EQ(f.trk.direction(), 1);
}

// A closure at an angle no step count can express (an absurd rate or time jump) is off
// every magnet, never an integer overflow (found by tests/fuzz/rm_fuzz.cpp, UBSan).
TEST(ControlPointTracker, AnAbsurdStepIsSpuriousAndThenLost) {
  for (const double angle : {1e300, -1e300, 1e19, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()}) {
    Fixture f;
    f.trk.start_from_rest(0.0);
    ASSERT_EQ(f.at(kQ).kind, Kind::acquired);
    EXPECT_EQ(f.at(angle).kind, Kind::spurious) << angle;
    EXPECT_EQ(f.at(angle).kind, Kind::spurious) << angle;
    EXPECT_EQ(f.at(angle).kind, Kind::lost) << angle;
  }
}

TEST(ControlPointTracker, BackwardsFromRestIsTheLastMagnet) {
  Fixture f;
  f.trk.start_from_rest(5.0);
  const auto d = f.at(5.0 - kQ);
  EXPECT_EQ(d.magnet, 3);
  EXPECT_EQ(f.trk.direction(), -1);
  EXPECT_EQ(f.at(5.0 - 2 * kQ).magnet, 2);
}

TEST(ControlPointTracker, MissedAndSpuriousClosures) {
  Fixture f;
  f.trk.start_from_rest(0.0);
  f.at(kQ);
  auto d = f.at(3 * kQ);  // magnet 2 missed
  EXPECT_EQ(d.kind, Kind::accepted);
  EXPECT_EQ(d.steps, 2);
  EXPECT_EQ(d.magnet, 3);
  EXPECT_NEAR(d.known, std::numbers::pi, 1e-12);
  EXPECT_EQ(f.at(3 * kQ + 0.02).kind, Kind::spurious);       // a step near 0
  EXPECT_EQ(f.at(3 * kQ + 0.45 * kQ).kind, Kind::spurious);  // off every magnet
  EXPECT_EQ(f.at(4 * kQ, 0.2 * kW).kind, Kind::spurious);    // too narrow
  d = f.at(4 * kQ);  // measured from the last accepted control point
  EXPECT_EQ(d.kind, Kind::accepted);
  EXPECT_EQ(d.magnet, 0);
}

TEST(ControlPointTracker, ThreeMisfitsInARowLoseTracking) {
  Fixture f;
  f.trk.start_from_rest(0.0);
  f.at(kQ);
  EXPECT_EQ(f.at(1.5 * kQ).kind, Kind::spurious);
  EXPECT_EQ(f.at(2.5 * kQ).kind, Kind::spurious);
  EXPECT_EQ(f.at(3.5 * kQ).kind, Kind::lost);
  EXPECT_FALSE(f.trk.acquired());
}

TEST(ControlPointTracker, DirectionChange) {
  Fixture f;
  f.trk.start_from_rest(0.0);
  f.at(kQ);
  f.at(2 * kQ);
  const auto d = f.at(kQ);  // back to magnet 1
  EXPECT_EQ(d.steps, -1);
  EXPECT_EQ(d.magnet, 1);
  EXPECT_EQ(f.trk.direction(), -1);
}

TEST(ControlPointTracker, WideAcquiresAndCorrects) {
  Fixture f;
  f.o.index = IndexAcquisition::wide;
  double a = 0.3;
  // Before the index: waiting (collecting widths).
  for (int k = 0; k < 3; ++k) EXPECT_EQ(f.at(a += kQ).kind, Kind::waiting);
  auto d = f.at(a += kQ, 2.0 * kW);
  EXPECT_EQ(d.kind, Kind::acquired);
  EXPECT_EQ(d.magnet, 0);
  EXPECT_EQ(f.at(a += kQ).magnet, 1);
  EXPECT_EQ(f.at(a += kQ).magnet, 2);
  // A slip: the next wide closure arrives where tracking expects magnet 1 → re-anchored.
  f.at(a += kQ);           // 3
  d = f.at(a += 2 * kQ, 2.0 * kW);  // tracking says magnet 1 (missed 0), width says index
  EXPECT_EQ(d.kind, Kind::reacquired);
  EXPECT_EQ(d.magnet, 0);
  EXPECT_EQ(f.at(a += kQ).magnet, 1);
}

TEST(ControlPointTracker, UsesCalibratedMagnetAngles) {
  RmOptions o;
  o.index_tolerance = 0.05;
  MagnetCalibration mag(4, true);
  // Teach the calibration magnet 1 at 100°: one revolution 0 → 0.
  const double m1 = 100.0 * deg_to_rad;
  mag.on_control_point(0, 0.0, true);
  mag.on_control_point(1, m1, true);
  mag.on_control_point(2, std::numbers::pi, true);
  mag.on_control_point(3, 3 * kQ, true);
  ASSERT_TRUE(mag.on_control_point(4, 2 * std::numbers::pi, true));
  ControlPointTracker trk(o, mag);
  trk.start_from_rest(0.0);
  const auto d = trk.on_closure({1.0, m1, kW});
  EXPECT_EQ(d.magnet, 1);
  EXPECT_NEAR(d.residual, 0.0, 1e-12);
}

}  // namespace
}  // namespace rimu
