// MagnetCalibration and AxialCalibration against scripted cases.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "core/rm/axial_calibration.hpp"
#include "core/rm/magnet_calibration.hpp"
#include "core/units.hpp"

namespace rimu {
namespace {


TEST(MagnetCalibration, ConvergesToScriptedOffsetsWhateverTheGyroScale) {
  const double truth[4] = {0.0, 90.5 * deg_to_rad, 179.6 * deg_to_rad, 270.3 * deg_to_rad};
  MagnetCalibration mag(4, true);
  EXPECT_NEAR(mag.angle(1), std::numbers::pi / 2, 1e-15);  // nominal before any revolution
  const double gyro_scale = 1.013, gyro_offset = 3.7;
  bool updated = false;
  for (std::int64_t p = 0; p <= 4 * 5; ++p) {
    const std::int64_t turns = p / 4;
    const double theta = truth[p % 4] + 2 * std::numbers::pi * static_cast<double>(turns);
    if (p == 6) continue;  // a missed closure: magnet 2 absent from that revolution
    updated |= mag.on_control_point(p, gyro_offset + gyro_scale * theta, true);
  }
  EXPECT_TRUE(updated);
  EXPECT_EQ(mag.revolutions(), 5);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(mag.angle(k), truth[k], 1e-12) << k;
  EXPECT_NEAR(mag.position(5), truth[1] + 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(mag.position(-1), truth[3] - 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(mag.separation(3, 2), truth[1] + 2 * std::numbers::pi - truth[3], 1e-12);
}

TEST(MagnetCalibration, AnglesAndTheLastUpdatesMove) {
  const double truth[4] = {0.0, 90.5 * deg_to_rad, 179.6 * deg_to_rad, 270.3 * deg_to_rad};
  MagnetCalibration mag(4, true);
  EXPECT_EQ(mag.last_move(), 0.0);
  auto revolution = [&](int turns) {
    bool updated = false;
    for (std::int64_t p = 4 * turns; p <= 4 * (turns + 1); ++p)
      updated = mag.on_control_point(p, truth[p % 4] + 2 * std::numbers::pi * static_cast<double>(p / 4), true);
    return updated;
  };
  ASSERT_TRUE(revolution(0));
  EXPECT_NEAR(mag.last_move(), 0.5 * deg_to_rad, 1e-12) << "from the nominal angles: magnet 1's 0.5°";
  const MagnetCalibration::Angles a = mag.angles();
  for (int k = 0; k < MagnetCalibration::kMax; ++k)
    EXPECT_EQ(a[static_cast<std::size_t>(k)], k < 4 ? mag.angle(k) : 0.0) << k;
  ASSERT_TRUE(revolution(1));
  EXPECT_NEAR(mag.last_move(), 0.0, 1e-12) << "the same angles again";
}

TEST(MagnetCalibration, BackwardsAndDisabled) {
  const double truth[4] = {0.0, 91.0 * deg_to_rad, 180.0 * deg_to_rad, 269.0 * deg_to_rad};
  MagnetCalibration mag(4, true);
  for (std::int64_t p = 0; p >= -8; --p) {
    const std::int64_t turns = (p - 3) / 4;  // floor for p ≤ 0
    const std::int64_t k = p - 4 * turns;
    mag.on_control_point(p, -1.0 + 0.99 * (truth[k] + 2 * std::numbers::pi * static_cast<double>(turns)), true);
  }
  EXPECT_EQ(mag.revolutions(), 2);
  EXPECT_NEAR(mag.angle(3), truth[3], 1e-12);
  EXPECT_NEAR(mag.angle(1), truth[1], 1e-12);
  MagnetCalibration off(4, false);
  EXPECT_FALSE(off.on_control_point(0, 0.0, true));
  EXPECT_NEAR(off.angle(3), 1.5 * std::numbers::pi, 1e-15);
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

TEST(MagnetCalibration, ARevolutionWithAMagnetBeyondAQuarterSpacingIsLeftOut) {
  // Magnet 2 seen at 110° (nominal 180°, a quarter spacing 22.5°): closures counted wrongly.
  MagnetCalibration mag(4, true);
  const double bad[5] = {0.0, 90.0, 110.0, 270.0, 360.0};
  for (std::int64_t p = 0; p <= 4; ++p) EXPECT_FALSE(mag.on_control_point(p, bad[p] * deg_to_rad, true));
  EXPECT_EQ(mag.revolutions(), 0);
  EXPECT_NEAR(mag.angle(1), std::numbers::pi / 2, 1e-15);  // magnet 1's fine angle is not kept either
  // The next revolution (opened by the rejected one's end) counts.
  const double good[3] = {91.0, 181.0, 271.0};
  for (std::int64_t p = 5; p <= 7; ++p) EXPECT_FALSE(mag.on_control_point(p, good[p - 5] * deg_to_rad + two_pi, true));
  EXPECT_TRUE(mag.on_control_point(8, 2.0 * two_pi, true));
  EXPECT_EQ(mag.revolutions(), 1);
  EXPECT_NEAR(mag.angle(2), 181.0 * deg_to_rad, 1e-12);
}

TEST(MagnetCalibration, SavedAnglesAtTheQuarterSpacingBoundStayWithinIt) {
  // validate() accepts |a − k·spacing| ≤ a quarter spacing; sum/count of a loaded angle must
  // not round past that (12 magnets, 11 revolutions, magnet 6 did: the daemon would have saved
  // a file that it then refuses to load).
  for (int m = 2; m <= MagnetCalibration::kMax; ++m)
    for (int revs : {1, 3, 7, 11, 16}) {
      const double spacing = two_pi / m;
      for (double side : {-0.25, 0.25}) {
        std::array<double, MagnetCalibration::kMax> angles{};
        for (int k = 1; k < m; ++k) angles[static_cast<std::size_t>(k)] = k * spacing + side * spacing;
        MagnetCalibration mag(m, true);
        mag.load(angles.data(), revs);
        for (int k = 1; k < m; ++k)
          EXPECT_LE(std::abs(mag.angle(k) - k * spacing), 0.25 * spacing) << m << " magnets, " << revs << " revs, k " << k;
      }
    }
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
    const double theta = static_cast<double>(p) * std::numbers::pi / 2;
    found = ax.on_control_point(p, 4, 10.0 + 0.6 * static_cast<double>(p), (1 + scale) * theta, p > 1);
  }
  EXPECT_TRUE(found);
  EXPECT_NEAR(ax.scale(), scale, 1e-12);
  EXPECT_NEAR(ax.correct(bias + (1 + scale) * 2.5), 2.5, 1e-12);
}

// A window whose angle is 10 % off (a spurious closure taken for a magnet) gives no scale
// (|s| ≥ 5 % is no gyro; installation() would save what validate refuses, found by
// tests/fuzz/rm_fuzz.cpp); the window starts again there and the next one counts.
TEST(AxialCalibration, AnImpossibleScaleStartsTheWindowAgain) {
  const RmOptions o = axial_opts();
  AxialCalibration ax(o);
  for (int i = 0; i < 1000; ++i) ax.add_locked(i * 0.01, {0.0, 0.0, 9.81}, 0.002);
  ASSERT_TRUE(ax.freeze_bias(10.0));
  const std::int64_t need = static_cast<std::int64_t>(o.axial_scale_revs) * 4;
  ax.on_control_point(0, 4, 20.0, 0.0, true);
  for (std::int64_t p = 1; p <= need; ++p)
    EXPECT_FALSE(ax.on_control_point(p, 4, 20.0 + 0.6 * p, 1.1 * p * std::numbers::pi / 2, true)) << p;
  EXPECT_FALSE(ax.scale_valid());
  EXPECT_FALSE(ax.done());
  // From the last of them, whole revolutions with a 0.1 % scale error.
  const double a0 = 1.1 * need * std::numbers::pi / 2;
  bool last = false;
  for (std::int64_t p = need + 1; p <= 2 * need; ++p)
    last = ax.on_control_point(p, 4, 20.0 + 0.6 * p, a0 + 1.001 * (p - need) * std::numbers::pi / 2, true);
  EXPECT_TRUE(last);
  EXPECT_TRUE(ax.done());
  EXPECT_NEAR(ax.scale(), 0.001, 1e-12);
}

TEST(AxialCalibration, KeepsTheEarthRateWithLatitudeAndVerticalAxis) {
  RmOptions o = axial_opts();
  o.latitude_deg = 50.0;
  const double earth = earth_rate * std::sin(50.0 * deg_to_rad);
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
    EXPECT_TRUE(ax.on_control_point(8, 4, 20.0 + 2 * T, 4 * std::numbers::pi + sgn * earth * 2 * T, true));
    EXPECT_NEAR(ax.scale(), 0.0, 1e-12);
  }
  // Horizontal axis: the Earth's z component is unknown, the bias absorbs it.
  AxialCalibration h(o);
  for (int i = 0; i < 500; ++i) h.add_locked(i * 0.01, {9.81, 0.0, 0.2}, 0.003);
  ASSERT_TRUE(h.freeze_bias(5.0));
  EXPECT_FALSE(h.vertical());
  EXPECT_NEAR(h.bias(), 0.003, 1e-15);
  EXPECT_FALSE(h.earth_kept());
}

// A horizontal axis pointing south at 50.45° (the simulator's horizontal case): with its
// azimuth the Earth's axial part, −ω_ie·cos φ = −9.58 °/h, is kept; a tilted axis takes
// both components. Without the azimuth it stays in the bias (test above).
TEST(AxialCalibration, KeepsTheEarthRateOfAnAxisWithKnownAzimuth) {
  RmOptions o;
  o.latitude_deg = 50.45;
  o.axis_azimuth_deg = 180.0;
  const double lat = 50.45 * deg_to_rad;
  const double e_south = -earth_rate * std::cos(lat);
  EXPECT_NEAR(e_south / deg_to_rad * 3600.0, -9.577, 0.001);
  AxialCalibration h(o);
  for (int i = 0; i < 1000; ++i) h.add_locked(i * 0.01, {0.0, 9.81, 0.0}, 0.003 + e_south);
  ASSERT_TRUE(h.freeze_bias(10.0));
  EXPECT_TRUE(h.earth_kept());
  EXPECT_NEAR(h.bias(), 0.003, 1e-15);
  // Elevated 30° towards north-east (azimuth 45°).
  o.axis_azimuth_deg = 45.0;
  const double el = 30.0 * deg_to_rad;
  const double e = earth_rate *
                   (std::sin(lat) * std::sin(el) + std::cos(lat) * std::cos(el) * std::cos(45.0 * deg_to_rad));
  AxialCalibration t(o);
  for (int i = 0; i < 1000; ++i)
    t.add_locked(i * 0.01, {9.81 * std::cos(el), 0.0, 9.81 * std::sin(el)}, 0.003 + e);
  ASSERT_TRUE(t.freeze_bias(10.0));
  EXPECT_NEAR(t.bias(), 0.003, 1e-15);
  // The scale does not take the kept Earth's rate for a scale error.
  t.on_control_point(0, 4, 20.0, 0.0, true);
  for (std::int64_t p = 1; p <= 32; ++p)
    t.on_control_point(p, 4, 20.0 + 0.6 * static_cast<double>(p),
                       static_cast<double>(p) * std::numbers::pi / 2 + e * 0.6 * static_cast<double>(p), true);
  ASSERT_TRUE(t.scale_valid());
  EXPECT_NEAR(t.scale(), 0.0, 1e-12);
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


// The locked mean over a long lock: only the newest window, and never the margin before
// the motion (the ramp); the window is bounded in coarse blocks beyond the fine ones.
TEST(LockedMean, WindowAndMarginOverALongLock) {
  LockedMean m(60.0, 0.5);
  for (int i = 0; i < 20000; ++i) {  // 200 s at 100 Hz
    const double t = i * 0.01;
    const double w = t < 130.0 ? 0.1 : (t >= 199.6 ? 0.5 : 0.002);
    m.add(t, {0, 0, 9.81}, w);
  }
  const LockedMean::Mean r = m.mean_before(200.0);
  EXPECT_NEAR(r.wz, 0.002, 1e-15);
  EXPECT_LE(r.t1, 199.5 + 1e-9);
  EXPECT_GE(r.t1, 199.5 - LockedMean::kFineS - 0.01);
  EXPECT_LE(r.seconds(), 60.0);
  EXPECT_GE(r.seconds(), 60.0 - 60.0 / 48.0 - 0.01);
  EXPECT_NEAR(r.acc.z(), 9.81, 1e-12);
  // Without a margin the ramp's start is in the mean: this is what the margin is for.
  LockedMean no_margin(60.0, 0.0);
  for (int i = 0; i < 20000; ++i) {
    const double t = i * 0.01;
    no_margin.add(t, {0, 0, 9.81}, t >= 199.6 ? 0.5 : 0.002);
  }
  EXPECT_GT(no_margin.mean_before(200.0).wz - 0.002, 1e-3);
  // Nothing before the margin: no mean.
  LockedMean short_lock(60.0, 0.5);
  for (int i = 0; i < 40; ++i) short_lock.add(i * 0.01, {0, 0, 9.81}, 0.002);
  EXPECT_EQ(short_lock.mean_before(0.4).n, 0.0);
}

// The whole locked interval up to the window is used (not only its last 10 s): a bias
// that differs in the first half of a 30 s lock moves the estimate by its share.
TEST(AxialCalibration, BiasUsesTheWholeLockedInterval) {
  RmOptions o;  // defaults: 60 s window, 0.5 s margin
  AxialCalibration ax(o);
  for (int i = 0; i < 3000; ++i) ax.add_locked(i * 0.01, {0, 0, 9.81}, i < 1500 ? 0.001 : 0.003);
  ASSERT_TRUE(ax.freeze_bias(30.0));
  // 15 s at 0.001 and 14.5 s at 0.003 (the last 0.5 s is the margin).
  EXPECT_NEAR(ax.bias(), (15.0 * 0.001 + 14.5 * 0.003) / 29.5, 2e-6);
  EXPECT_NEAR(ax.locked_seconds(), 29.5, 0.06);
}

// Joint bias and scale (METHOD item 7): when the bias has drifted by d between the lock
// and the revolutions, the scale takes it up so that, at the calibration rate, the
// corrected rate is exact: ω_z' = ((1+s)Ω + b + d − b) / (1 + ŝ) = Ω.
TEST(AxialCalibration, ScaleAbsorbsTheBiasDriftOfItsRevolutions) {
  RmOptions o;  // 8 revolutions by default
  AxialCalibration ax(o);
  const double b = 0.002, d = 1.0e-4, s = 0.001, rate = 150.0 * deg_to_rad;
  for (int i = 0; i < 3000; ++i) ax.add_locked(i * 0.01, {0, 0, 9.81}, b);
  ASSERT_TRUE(ax.freeze_bias(30.0));
  const double step_t = (std::numbers::pi / 2) / rate, t0 = 31.5;
  int changes = 0;
  std::int64_t p = 1;
  for (; p <= 1 + 4 * 10 && !ax.done(); ++p) {
    const double t = t0 + static_cast<double>(p - 1) * step_t;
    // cumulative angle of (ω_z − b): (1 + s)·θ + d·t
    const double a = (1 + s) * static_cast<double>(p) * std::numbers::pi / 2 + d * t;
    if (ax.on_control_point(p, 4, t, a, p > 1)) ++changes;
    // A provisional scale after each whole revolution, final after eight.
    EXPECT_EQ(ax.scale_valid(), p >= 5);
    if (ax.scale_valid()) {
      EXPECT_EQ(ax.scale_revs(), static_cast<int>((p - 1) / 4));
    }
  }
  ASSERT_TRUE(ax.done());
  EXPECT_EQ(changes, 8);
  EXPECT_EQ(p - 1, 1 + 32);  // exactly 8 revolutions after the first control point
  EXPECT_EQ(ax.scale_revs(), 8);
  EXPECT_NEAR(ax.scale_t0(), t0, 1e-12);
  EXPECT_NEAR(ax.scale_t1(), t0 + 32 * step_t, 1e-12);
  EXPECT_NEAR(ax.scale(), s + d / rate, 1e-12);
  EXPECT_NEAR(ax.correct((1 + s) * rate + b + d), rate, 1e-12);
  // Standing still the locked bias holds: the drift shows, scaled.
  EXPECT_NEAR(ax.correct(b + d), d / (1 + ax.scale()), 1e-15);
}

// The revolution window's white noise: a rate error N_g/√ΔT (METHOD Eq. 3 yardstick:
// ε = that × T). Sample-level Monte Carlo with a fixed seed: three revolutions leave
// √(8/3) more than eight.
TEST(AxialCalibration, WhiteNoiseShareFallsWithTheRevolutionWindow) {
  const double ng = 0.007 * deg_to_rad, hz = 100.0, rate = 150.0 * deg_to_rad, s = 0.001;
  std::mt19937_64 rng(20240607);
  std::normal_distribution<double> normal(0.0, ng * std::sqrt(hz));
  auto rms_rate_error = [&](int revs) {
    RmOptions o;
    o.axial_scale_revs = revs;
    double sum2 = 0.0;
    const int trials = 120;
    for (int k = 0; k < trials; ++k) {
      AxialCalibration ax(o);
      for (int i = 0; i < 200; ++i) ax.add_locked(i / hz, {0, 0, 9.81}, 0.0);
      if (!ax.freeze_bias(2.0)) return -1.0;
      // Samples from t = 2 s; control points every 90° (sub-sample: the trapezoid angle
      // interpolated linearly to the closure time).
      double a = 0.0, w_prev = (1 + s) * rate + normal(rng), t_prev = 2.0;
      std::int64_t p = 0;
      const double step_t = (std::numbers::pi / 2) / rate;
      double next_cp = 2.0 + 0.5 * step_t;
      for (int i = 1; !ax.done() && i < 100000; ++i) {
        const double t = 2.0 + i / hz, w = (1 + s) * rate + normal(rng);
        const double a_new = a + 0.5 * (w_prev + w) / hz;
        while (next_cp <= t && !ax.done()) {
          const double f = (next_cp - t_prev) * hz;
          ++p;
          ax.on_control_point(p, 4, next_cp, a + f * (a_new - a), p > 1);
          next_cp += step_t;
        }
        a = a_new;
        w_prev = w;
        t_prev = t;
      }
      const double e = ax.correct((1 + s) * rate) - rate;
      sum2 += e * e;
    }
    return std::sqrt(sum2 / trials);
  };
  const double e3 = rms_rate_error(3), e8 = rms_rate_error(8);
  const double want3 = ng / std::sqrt(3 * 2 * std::numbers::pi / rate), want8 = ng / std::sqrt(8 * 2 * std::numbers::pi / rate);
  EXPECT_NEAR(e3, want3, 0.2 * want3);
  EXPECT_NEAR(e8, want8, 0.2 * want8);
  EXPECT_LT(e8, 0.8 * e3);
}

}  // namespace
}  // namespace rimu
