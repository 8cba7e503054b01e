// The axial accelerometer's error against normal gravity (issue 19 item 4): the estimator on
// its own, and the engine on a closed-form stream with a standing vehicle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "core/earth_model.hpp"
#include "core/rm/axial_accelerometer.hpp"
#include "core/units.hpp"
#include "synth.hpp"

namespace rimu::test {
namespace {

RmOptions axial_acc_site(double lat_deg = 50.45, double height_m = 0.0) {
  RmOptions o;
  o.latitude_deg = lat_deg;
  o.height_m = height_m;
  return o;
}

/// Gravity seen by a sensor whose axis is tilted by `tilt` (about x), plus an axial error.
Eigen::Vector3d standing_force(double gamma, double tilt, double axial_error, double sign = 1.0) {
  return {0.0, gamma * std::sin(tilt), sign * gamma * std::cos(tilt) + axial_error};
}

TEST(AxialAccelerometer, TakesTheErrorBeyondNormalGravityAtAnyObservableTilt) {
  const RmOptions o = axial_acc_site(50.45, 250.0);
  for (const double tilt_deg : {0.0, 5.0, 30.0, 44.0}) {
    for (const double sign : {1.0, -1.0}) {  // the axis up or down
      AxialAccelerometer a(o);
      ASSERT_TRUE(a.site_known());
      EXPECT_NEAR(a.gravity(), earth::normal_gravity(50.45 * deg_to_rad, 250.0), 1e-12);
      const double error = 0.0235;  // 2.4 mg
      double applied = 0.0;
      for (int k = 0; k < 30; ++k) {  // 0.6 s segments, each corrected by what was applied
        if (const auto change = a.add(standing_force(a.gravity(), tilt_deg * deg_to_rad, error - applied, sign), 0.6))
          applied += *change;
      }
      EXPECT_TRUE(a.observable()) << tilt_deg;
      EXPECT_NEAR(applied, error, 1e-12) << tilt_deg << " " << sign;
      EXPECT_NEAR(a.value(), error, 1e-12);
    }
  }
}

TEST(AxialAccelerometer, NormalGravityFollowsLatitudeAndHeight) {
  // Somigliana: 9.7803 at the equator, 9.8322 at the poles; −3.09e-6 m/s² per metre up.
  EXPECT_NEAR(AxialAccelerometer(axial_acc_site(0.0)).gravity(), 9.7803253359, 1e-9);
  EXPECT_NEAR(AxialAccelerometer(axial_acc_site(90.0)).gravity(), 9.8321849378, 1e-9);
  const double g0 = AxialAccelerometer(axial_acc_site(50.45, 0.0)).gravity();
  const double g1 = AxialAccelerometer(axial_acc_site(50.45, 1000.0)).gravity();
  EXPECT_NEAR((g1 - g0) / 1000.0, -3.086e-6, 0.01e-6);
}

TEST(AxialAccelerometer, SaysWhenItCannotTell) {
  RmOptions none;  // no latitude: no normal gravity
  AxialAccelerometer a(none);
  EXPECT_FALSE(a.site_known());
  for (int k = 0; k < 30; ++k) EXPECT_FALSE(a.add({0, 0, 9.9}, 0.6));
  // A horizontal axis (gravity in the plane): an in-plane error δ would cost δ·tan(tilt).
  const RmOptions o = axial_acc_site();
  AxialAccelerometer h(o);
  for (int k = 0; k < 30; ++k) EXPECT_FALSE(h.add(standing_force(h.gravity(), 80.0 * deg_to_rad, 0.02), 0.6));
  EXPECT_FALSE(h.observable());
  // A standstill shorter than 10 s (four revolutions of 2.4 s) gives nothing yet.
  AxialAccelerometer s(o);
  for (int k = 0; k < 16; ++k) EXPECT_FALSE(s.add(standing_force(s.gravity(), 0.0, 0.01), 0.6));
  // A change larger than the limit is motion the detector missed: not taken, sums restart,
  // and this standstill gives no more.
  AxialAccelerometer m(o);
  const auto feed = [&](double error, int segments, bool have) {
    std::optional<double> last;
    for (int k = 0; k < segments; ++k)
      if (const auto c = m.add(standing_force(m.gravity(), 0.0, error - m.value()), 0.6, have)) last = c;
    return last;
  };
  EXPECT_FALSE(feed(0.8, 30, false));
  EXPECT_EQ(m.rejected(), 1);
  EXPECT_EQ(m.seconds(), 0.0);
  EXPECT_FALSE(feed(0.01, 30, false)) << "the standstill was closed";
  // Once there is an estimate, what a bias drifts between standstills is the limit: a 3 mg
  // jump is motion, a 1 mg one is taken.
  m.end_standstill();
  EXPECT_FALSE(feed(0.03, 30, true));
  EXPECT_EQ(m.rejected(), 2);
  m.end_standstill();
  const auto small = feed(0.01, 30, true);
  ASSERT_TRUE(small);
  EXPECT_NEAR(*small, 0.01, 1e-12);
  EXPECT_NEAR(m.value(), 0.01, 1e-12);
  // Bad input changes nothing.
  EXPECT_FALSE(m.add({NAN, 0.0, 9.8}, 0.6, true));
  EXPECT_FALSE(m.add(standing_force(m.gravity(), 0.0, 0.0), -1.0, true));
  EXPECT_NEAR(m.value(), 0.01, 1e-12);
}

TEST(AxialAccelerometer, ARoadThatPassesForStandingIsNotTaken) {
  const RmOptions o = axial_acc_site();
  // A car cruising on a smooth road, which the vehicle detector can take for standing: its
  // heave (here ±7 mg at 0.13 and 0.3 Hz) moves whole revolutions' means by more than white
  // noise allows (6σ: 0.65 mg between two revolutions of 2.4 s).
  AxialAccelerometer road(o);
  const double g = road.gravity();
  for (int k = 0; k < 500; ++k) {
    const double t = 0.6 * k;
    const double heave = 0.04 * std::sin(2.0 * std::numbers::pi * 0.3 * t) + 0.03 * std::sin(2.0 * std::numbers::pi * 0.13 * t + 1.0);
    EXPECT_FALSE(road.add({0.0, 0.0, g + 0.002 + heave}, 0.6)) << t;
  }
  EXPECT_GT(road.rejected(), 0);
  EXPECT_EQ(road.value(), 0.0);
  // A smooth start from rest after a true standstill: springs that pitch by k·a read k·a²
  // more on the axis (0.8 m/s² at k = 0.0105 rad per m/s²: 0.7 mg); steady, so the
  // revolutions agree with each other, but not with the standstill's reference.
  AxialAccelerometer start(o);
  for (int k = 0; k < 30; ++k) start.add({0.0, 0.0, g + 0.002 - start.value()}, 0.6);
  ASSERT_NEAR(start.value(), 0.002, 1e-12);
  const double pitch = 0.0105 * 0.8;
  const Eigen::Vector3d accelerating(0.8 * std::cos(pitch) - g * std::sin(pitch), 0.0,
                                     g * std::cos(pitch) + 0.8 * std::sin(pitch) + 0.002 - start.value());
  const int before = start.rejected();
  for (int k = 0; k < 40; ++k) EXPECT_FALSE(start.add(accelerating, 0.6, true));
  EXPECT_EQ(start.rejected(), before + 1);
  EXPECT_NEAR(start.value(), 0.002, 1e-12);
}

TEST(AxialAccelerometer, TheEngineCorrectsTheAxialOutputAtAStandstillAndHoldsIt) {
  Synth s;
  s.t_lock = 10.0;
  const double gamma = earth::normal_gravity(50.45 * deg_to_rad, 0.0);
  const double fz = std::sqrt(gamma * gamma - 0.05 * 0.05 - 0.03 * 0.03);
  s.f_body = {0.05, -0.03, fz};  // standing on a slight slope: |f| = γ
  s.acc_z_bias = 0.04;  // 4 mg: the estimate's step is beyond the detector's still_force_m_s2
  RmOptions o = synth_site_options();
  Collect c;
  RmEngine eng(o, c);
  s.run(eng, 80.0);
  EXPECT_EQ(eng.status().axial_acc_state, GravityFitState::estimated);
  EXPECT_NEAR(eng.status().axial_acc, 0.04, 1e-6);
  EXPECT_TRUE(c.has_event("axial_acc_estimated"));
  EXPECT_TRUE(c.has_event("vehicle_standing"));
  EXPECT_FALSE(c.has_event("vehicle_moving")) << "the estimate's own step is no motion";
  int late = 0;
  for (const Output& x : c.out) {
    if (!x.rm || to_seconds(x.t_ns) < s.t_start + 60.0) continue;
    EXPECT_NEAR(x.acc.z(), fz, 1e-5) << to_seconds(x.t_ns);
    ++late;
  }
  EXPECT_GT(late, 10);
  // Kept with the installation, and applied from the start of the next run.
  const InstallationCalibration saved = eng.installation();
  EXPECT_NEAR(saved.axial_acc, 0.04, 1e-6);
  EXPECT_GT(saved.axial_acc_s, 5.0);
  Collect none;
  RmEngine next(o, none, &saved);
  EXPECT_EQ(next.status().axial_acc_state, GravityFitState::estimated);
  EXPECT_NEAR(next.status().axial_acc, 0.04, 1e-6);
}

}  // namespace
}  // namespace rimu::test
