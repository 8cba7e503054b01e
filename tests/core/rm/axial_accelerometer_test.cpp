// The axial accelerometer's error against normal gravity (issue 19 item 4): the estimator on
// its own, and the engine on a closed-form stream with a standing vehicle.
#include <gtest/gtest.h>

#include <cmath>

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
      for (int k = 0; k < 20; ++k) {  // 0.6 s segments, each corrected by what was applied
        a.add(standing_force(a.gravity(), tilt_deg * deg_to_rad, error - applied, sign), 0.6);
        if (const auto change = a.update()) applied += *change;
      }
      EXPECT_TRUE(a.observable()) << tilt_deg;
      EXPECT_NEAR(applied, error, 1e-12) << tilt_deg << " " << sign;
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
  for (int k = 0; k < 20; ++k) a.add({0, 0, 9.9}, 0.6);
  EXPECT_FALSE(a.update());
  // A horizontal axis (gravity in the plane): an in-plane error δ would cost δ·tan(tilt).
  const RmOptions o = axial_acc_site();
  AxialAccelerometer h(o);
  for (int k = 0; k < 20; ++k) h.add(standing_force(h.gravity(), 80.0 * deg_to_rad, 0.02), 0.6);
  EXPECT_FALSE(h.observable());
  EXPECT_FALSE(h.update());
  // A change larger than the limit is motion the detector missed: not taken, sums restart.
  AxialAccelerometer m(o);
  for (int k = 0; k < 20; ++k) m.add(standing_force(m.gravity(), 0.0, 0.8), 0.6);
  EXPECT_FALSE(m.update());
  EXPECT_EQ(m.rejected(), 1);
  EXPECT_EQ(m.seconds(), 0.0);
  // Once there is an estimate, what a bias drifts between standstills is the limit: a 3 mg
  // jump is motion, a 1 mg one is taken.
  for (int k = 0; k < 20; ++k) m.add(standing_force(m.gravity(), 0.0, 0.03), 0.6);
  EXPECT_FALSE(m.update(true));
  EXPECT_EQ(m.rejected(), 2);
  for (int k = 0; k < 20; ++k) m.add(standing_force(m.gravity(), 0.0, 0.01), 0.6);
  const auto small = m.update(true);
  ASSERT_TRUE(small);
  EXPECT_NEAR(*small, 0.01, 1e-12);
}

TEST(AxialAccelerometer, TheEngineCorrectsTheAxialOutputAtAStandstillAndHoldsIt) {
  Synth s;
  s.t_lock = 10.0;
  const double gamma = earth::normal_gravity(50.45 * deg_to_rad, 0.0);
  const double fz = std::sqrt(gamma * gamma - 0.05 * 0.05 - 0.03 * 0.03);
  s.f_body = {0.05, -0.03, fz};  // standing on a slight slope: |f| = γ
  s.acc_z_bias = 0.024;
  RmOptions o;
  o.sampling = Sampling::point;  // Synth's samples are values at their time
  o.mode = RmMode::increment;
  o.latitude_deg = 50.45;
  Collect c;
  RmEngine eng(o, c);
  s.run(eng, 80.0);
  EXPECT_EQ(eng.status().axial_acc_state, GravityFitState::estimated);
  EXPECT_NEAR(eng.status().axial_acc, 0.024, 1e-6);
  EXPECT_TRUE(c.has_event("axial_acc_estimated"));
  int late = 0;
  for (const Output& x : c.out) {
    if (!x.rm || to_seconds(x.t_ns) < s.t_start + 60.0) continue;
    EXPECT_NEAR(x.acc.z(), fz, 1e-5) << to_seconds(x.t_ns);
    ++late;
  }
  EXPECT_GT(late, 10);
  // Kept with the installation, and applied from the start of the next run.
  const InstallationCalibration saved = eng.installation();
  EXPECT_NEAR(saved.axial_acc, 0.024, 1e-6);
  EXPECT_GT(saved.axial_acc_s, 5.0);
  Collect none;
  RmEngine next(o, none, &saved);
  EXPECT_EQ(next.status().axial_acc_state, GravityFitState::estimated);
  EXPECT_NEAR(next.status().axial_acc, 0.024, 1e-6);
}

}  // namespace
}  // namespace rimu::test
