// MagnetCalibration and AxialCalibration against scripted cases.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rm/axial_calibration.hpp"
#include "core/rm/magnet_calibration.hpp"

namespace rimu {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

TEST(MagnetCalibration, ConvergesToScriptedOffsetsWhateverTheGyroScale) {
  const double truth[4] = {0.0, 90.5 * kDeg, 179.6 * kDeg, 270.3 * kDeg};
  MagnetCalibration mag(4, true);
  EXPECT_NEAR(mag.angle(1), kPi / 2, 1e-15);  // nominal before any revolution
  const double gyro_scale = 1.013, gyro_offset = 3.7;
  bool updated = false;
  for (std::int64_t p = 0; p <= 4 * 5; ++p) {
    const std::int64_t turns = p / 4;
    const double theta = truth[p % 4] + 2 * kPi * static_cast<double>(turns);
    if (p == 6) continue;  // a missed closure: magnet 2 absent from that revolution
    updated |= mag.on_control_point(p, gyro_offset + gyro_scale * theta, true);
  }
  EXPECT_TRUE(updated);
  EXPECT_EQ(mag.revolutions(), 5);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(mag.angle(k), truth[k], 1e-12) << k;
  EXPECT_NEAR(mag.position(5), truth[1] + 2 * kPi, 1e-12);
  EXPECT_NEAR(mag.position(-1), truth[3] - 2 * kPi, 1e-12);
  EXPECT_NEAR(mag.separation(3, 2), truth[1] + 2 * kPi - truth[3], 1e-12);
}

TEST(MagnetCalibration, BackwardsAndDisabled) {
  const double truth[4] = {0.0, 91.0 * kDeg, 180.0 * kDeg, 269.0 * kDeg};
  MagnetCalibration mag(4, true);
  for (std::int64_t p = 0; p >= -8; --p) {
    const std::int64_t turns = (p - 3) / 4;  // floor for p ≤ 0
    const std::int64_t k = p - 4 * turns;
    mag.on_control_point(p, -1.0 + 0.99 * (truth[k] + 2 * kPi * static_cast<double>(turns)), true);
  }
  EXPECT_EQ(mag.revolutions(), 2);
  EXPECT_NEAR(mag.angle(3), truth[3], 1e-12);
  EXPECT_NEAR(mag.angle(1), truth[1], 1e-12);
  MagnetCalibration off(4, false);
  EXPECT_FALSE(off.on_control_point(0, 0.0, true));
  EXPECT_NEAR(off.angle(3), 1.5 * kPi, 1e-15);
}

TEST(MagnetCalibration, BrokenSegmentRestartsTheRevolution) {
  MagnetCalibration mag(4, true);
  mag.on_control_point(0, 0.0, true);
  mag.on_control_point(1, 1.0, true);
  mag.on_control_point(2, 2.0, false);  // broken
  mag.on_control_point(3, 3.0, true);
  EXPECT_FALSE(mag.on_control_point(4, 4.0, true));  // opens a new revolution only
  EXPECT_EQ(mag.revolutions(), 0);
}

RmOptions axial_opts() {
  RmOptions o;
  o.axial_scale_revs = 2;
  return o;
}

TEST(AxialCalibration, RecoversBiasAndScale) {
  const RmOptions o = axial_opts();
  AxialCalibration ax(o);
  const double bias = 0.0021, scale = 0.001;
  for (int i = 0; i < 1000; ++i) ax.add_locked(i * 0.01, {0.0, 0.0, 9.81}, bias);
  ASSERT_TRUE(ax.freeze_bias(10.0));
  EXPECT_NEAR(ax.bias(), bias, 1e-15);
  EXPECT_TRUE(ax.vertical());
  EXPECT_FALSE(ax.earth_kept());  // latitude unknown: the Earth's rate is in the bias
  // Control points every 90°; cumulative angle of (ω_z − bias) = (1 + scale)·θ.
  bool found = false;
  for (std::int64_t p = 1; p <= 12 && !found; ++p) {
    const double theta = static_cast<double>(p) * kPi / 2;
    found = ax.on_control_point(p, 4, 10.0 + 0.6 * static_cast<double>(p), (1 + scale) * theta, p > 1);
  }
  EXPECT_TRUE(found);
  EXPECT_NEAR(ax.scale(), scale, 1e-12);
  EXPECT_NEAR(ax.correct(bias + (1 + scale) * 2.5), 2.5, 1e-12);
}

TEST(AxialCalibration, KeepsTheEarthRateWithLatitudeAndVerticalAxis) {
  RmOptions o = axial_opts();
  o.latitude_deg = 50.0;
  const double earth = AxialCalibration::kEarthRate * std::sin(50.0 * kDeg);
  for (double fz : {9.81, -9.81}) {
    AxialCalibration ax(o);
    const double sgn = fz > 0 ? 1.0 : -1.0;
    for (int i = 0; i < 1000; ++i) ax.add_locked(i * 0.01, {0.1, 0.0, fz}, 0.002 + sgn * earth);
    ASSERT_TRUE(ax.freeze_bias(10.0));
    EXPECT_TRUE(ax.earth_kept());
    EXPECT_NEAR(ax.bias(), 0.002, 1e-15);
    // Scale unaffected by the Earth's rate left in the integrated rate.
    const double T = 2.4;
    ax.on_control_point(0, 4, 20.0, 0.0, true);
    EXPECT_TRUE(ax.on_control_point(8, 4, 20.0 + 2 * T, 4 * kPi + sgn * earth * 2 * T, true));
    EXPECT_NEAR(ax.scale(), 0.0, 1e-12);
  }
  // Horizontal axis: the Earth's z component is unknown, the bias absorbs it.
  AxialCalibration h(o);
  for (int i = 0; i < 500; ++i) h.add_locked(i * 0.01, {9.81, 0.0, 0.2}, 0.003);
  ASSERT_TRUE(h.freeze_bias(5.0));
  EXPECT_FALSE(h.vertical());
  EXPECT_NEAR(h.bias(), 0.003, 1e-15);
}

TEST(AxialCalibration, RampAndShortLockAndWindow) {
  RmOptions o = axial_opts();
  o.axial_bias_window_s = 4.0;
  AxialCalibration ax(o);
  // 10 s locked: old samples outside the window have another bias; the last 0.25 s ramp.
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.01;
    const double w = t < 5.0 ? 0.01 : (t > 9.75 ? 0.05 : 0.002);
    ax.add_locked(t, {0, 0, 9.81}, w);
  }
  ASSERT_TRUE(ax.freeze_bias(10.0));
  EXPECT_NEAR(ax.bias(), 0.002, 1e-15);
  EXPECT_LE(ax.locked_seconds(), 4.0 + 0.2);
  AxialCalibration short_lock(o);
  for (int i = 0; i < 50; ++i) short_lock.add_locked(i * 0.01, {0, 0, 9.81}, 0.002);
  EXPECT_FALSE(short_lock.freeze_bias(0.5));
  EXPECT_EQ(short_lock.bias(), 0.0);
  RmOptions off = axial_opts();
  off.axial_calibration = false;
  AxialCalibration none(off);
  for (int i = 0; i < 500; ++i) none.add_locked(i * 0.01, {0, 0, 9.81}, 0.002);
  EXPECT_FALSE(none.freeze_bias(5.0));
}

}  // namespace
}  // namespace rimu
