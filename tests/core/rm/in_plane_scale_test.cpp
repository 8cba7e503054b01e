// The in-plane accelerometers' common scale error against normal gravity on a horizontal
// axis (issue 19 item 4): the estimator on its own, and the engine on a closed-form stream
// with a standing vehicle.
#include <gtest/gtest.h>

#include <cmath>

#include "core/earth_model.hpp"
#include "core/rm/in_plane_scale.hpp"
#include "core/units.hpp"
#include "synth.hpp"

namespace rimu::test {
namespace {

RmOptions scale_site() {
  RmOptions o;
  o.latitude_deg = 50.45;
  o.height_m = 120.0;
  return o;
}

/// Standing on a horizontal axis: gravity in the plane at `direction` about the axis, the
/// axis `elevation` above the horizontal; the in-plane pair reads it × (1 + scale), the
/// axial one + axial_error.
Eigen::Vector3d horizontal_force(double gamma, double elevation, double direction, double scale,
                                 double axial_error = 0.0) {
  const double xy = gamma * std::cos(elevation) * (1.0 + scale);
  return {xy * std::cos(direction), xy * std::sin(direction), gamma * std::sin(elevation) + axial_error};
}

double gravity_at_site() { return earth::normal_gravity(50.45 * deg_to_rad, 120.0); }

TEST(InPlaneScale, TakesTheCommonScaleAtAnyDirectionOfGravityInThePlane) {
  const RmOptions o = scale_site();
  const double gamma = gravity_at_site();
  for (const double elevation_deg : {0.0, 1.0, -2.9}) {
    for (const double direction_deg : {0.0, 37.0, 200.0}) {
      for (const double truth : {7e-4, -4.5e-4}) {
        InPlaneScale s(o);
        EXPECT_EQ(s.state(), GravityFitState::learning);
        for (int k = 0; k < 20; ++k) {  // 0.6 s segments, each corrected by what is applied
          const Eigen::Vector3d f = horizontal_force(gamma, elevation_deg * deg_to_rad, direction_deg * deg_to_rad, truth);
          Eigen::Vector3d corrected = f;
          corrected.head<2>() /= 1.0 + s.scale();
          s.add(corrected, 0.6);
        }
        EXPECT_EQ(s.state(), GravityFitState::estimated);
        EXPECT_NEAR(s.scale(), truth, 1e-9) << elevation_deg << " " << direction_deg;
        EXPECT_NEAR(s.seconds(), 12.0, 1e-9);
      }
    }
  }
}

// The axial accelerometer's correction changing within a standstill (an estimate applied
// mid-way) is no step for the standstill's revolutions: they compare as read, and the
// expected in-plane magnitude uses the correction in force now.
TEST(InPlaneScale, AnAxialCorrectionWithinTheStandstillDoesNotEndIt) {
  const RmOptions o = scale_site();
  const double gamma = gravity_at_site();
  const double elevation = 2.0 * deg_to_rad, axial_error = 0.03;  // 3 mg, corrected after 6 s
  InPlaneScale s(o);
  for (int k = 0; k < 40; ++k) {
    const double applied = k < 10 ? 0.0 : axial_error;
    Eigen::Vector3d f = horizontal_force(gamma, elevation, 0.3, 6e-4, axial_error);
    f.head<2>() /= 1.0 + s.scale();
    f.z() -= applied;
    s.add(f, 0.6, applied);
  }
  EXPECT_EQ(s.rejected(), 0) << "the step was taken for motion";
  EXPECT_EQ(s.state(), GravityFitState::estimated);
  EXPECT_NEAR(s.scale(), 6e-4, 2e-6);  // the axial error corrected: no e_z·tan(elevation) left
}

TEST(InPlaneScale, TheAxialErrorLeavesItsShareAlongGravity) {
  // e_z on the axial reading moves the expected in-plane magnitude √(γ² − f_z²): the
  // estimate takes e_z·f_z/(γ² − f_z²), so the output along gravity keeps e_z·tan(elevation).
  const RmOptions o = scale_site();
  const double gamma = gravity_at_site();
  const double elevation = 2.0 * deg_to_rad, axial_error = 0.02, truth = 5e-4;
  InPlaneScale s(o);
  for (int k = 0; k < 20; ++k) {
    Eigen::Vector3d f = horizontal_force(gamma, elevation, 1.0, truth, axial_error);
    f.head<2>() /= 1.0 + s.scale();
    s.add(f, 0.6);
  }
  const double fz = gamma * std::sin(elevation), fz_read = fz + axial_error;
  const double inplane = gamma * std::cos(elevation), expected = std::sqrt(gamma * gamma - fz_read * fz_read);
  EXPECT_NEAR(s.scale(), (1.0 + truth) * inplane / expected - 1.0, 1e-12);  // exactly what |f| = γ says
  // To first order: e_z·f_z/(γ² − f_z²), and the output along gravity keeps −e_z·tan(elevation).
  EXPECT_NEAR(s.scale() - truth, axial_error * fz / (gamma * gamma - fz * fz), 0.05 * 7.5e-5);
  const double along = inplane * (1.0 + truth) / (1.0 + s.scale()) - inplane;
  EXPECT_NEAR(along, -axial_error * std::tan(elevation), 0.05 * 7e-4);
}

TEST(InPlaneScale, SaysWhenItCannotTellAndRefusesMotion) {
  RmOptions none;  // no latitude: no normal gravity
  InPlaneScale n(none);
  EXPECT_EQ(n.state(), GravityFitState::no_site);
  EXPECT_FALSE(n.add({9.8, 0.0, 0.0}, 10.0));
  EXPECT_EQ(n.state(), GravityFitState::no_site);

  const RmOptions o = scale_site();
  const double gamma = gravity_at_site();
  // A vertical axis: standing, the plane sees no gravity. Beyond 3° of elevation the axial
  // accelerometer's error would leak e_z·tan(elevation): not taken either.
  for (const double elevation_deg : {90.0, 4.0, -30.0}) {
    InPlaneScale v(o);
    for (int k = 0; k < 20; ++k) EXPECT_FALSE(v.add(horizontal_force(gamma, elevation_deg * deg_to_rad, 0.0, 1e-3), 0.6));
    EXPECT_EQ(v.state(), GravityFitState::unobservable) << elevation_deg;
    EXPECT_EQ(v.scale(), 0.0);
  }
  // A standstill shorter than 10 s (four revolutions of 2.4 s): learning.
  InPlaneScale m(o);
  for (int k = 0; k < 16; ++k) EXPECT_FALSE(m.add(horizontal_force(gamma, 0.0, 0.0, 1e-3), 0.6));
  EXPECT_EQ(m.state(), GravityFitState::learning);
  // A first estimate beyond 0.5 % is motion the detector missed: refused, and this
  // standstill gives no more.
  InPlaneScale r(o);
  for (int k = 0; k < 24; ++k) r.add(horizontal_force(gamma, 0.0, 0.0, 8e-3), 0.6);
  EXPECT_NE(r.state(), GravityFitState::estimated);
  EXPECT_EQ(r.rejected(), 1);
  EXPECT_EQ(r.scale(), 0.0);
  r.end_standstill();  // the vehicle moved
  const auto feed = [&](double scale, int segments, double extra = 0.0) {
    for (int k = 0; k < segments; ++k) {
      Eigen::Vector3d f = horizontal_force(gamma, 0.0, 0.0, scale + (k == 0 ? extra : 0.0));
      f.head<2>() /= 1.0 + r.scale();
      r.add(f, 0.6);
    }
  };
  feed(5e-4, 20);
  ASSERT_EQ(r.state(), GravityFitState::estimated);
  EXPECT_NEAR(r.scale(), 5e-4, 1e-9);
  // A jolt inside a revolution: it disagrees with the standstill's reference, and this
  // standstill gives nothing more.
  const int refused = r.rejected();
  feed(5e-4, 4, 0.05);  // 0.5 m/s² more in one segment
  EXPECT_EQ(r.rejected(), refused + 1);
  feed(9e-4, 40);
  EXPECT_EQ(r.rejected(), refused + 1);
  EXPECT_NEAR(r.scale(), 5e-4, 1e-9);
  // The next standstill: a change within the noise of a revolution is followed at the
  // window's pace (60 s of standing).
  r.end_standstill();
  feed(9e-4, 100);
  EXPECT_GT(r.scale(), 8e-4);
  EXPECT_LT(r.scale(), 9e-4 + 1e-9);
  // Bad input changes nothing.
  EXPECT_FALSE(r.add({NAN, 0.0, 0.0}, 0.6));
  EXPECT_FALSE(r.add(horizontal_force(gamma, 0.0, 0.0, 9e-4), -1.0));
  EXPECT_LT(r.scale(), 9e-4 + 1e-9);
}

TEST(InPlaneScale, ASlowMotionThatPassesForStandingIsNotTaken) {
  // A car cruising on a smooth road: the detector may call it standing, but its acceleration
  // (0.1–0.3 m/s² along the road, lengthening |f|) changes from one revolution to the next.
  const RmOptions o = scale_site();
  const double gamma = gravity_at_site();
  InPlaneScale s(o);
  for (int k = 0; k < 200; ++k) {
    const double a = 0.2 + 0.1 * std::sin(0.7 * k);  // along the road: in the plane, across gravity
    const Eigen::Vector3d f(gamma, a, 0.0);
    s.add(f, 0.6);
  }
  EXPECT_NE(s.state(), GravityFitState::estimated);
  EXPECT_EQ(s.scale(), 0.0);
  EXPECT_GT(s.rejected(), 10);
  // A smooth start from rest before the detector sees it: steady 0.3 m/s² along the road
  // keeps the revolutions alike, but not like the standstill's reference.
  InPlaneScale start(o);
  for (int k = 0; k < 20; ++k) start.add({gamma * (1.0 + 4e-4) / (1.0 + start.scale()), 0.0, 0.0}, 0.6);
  ASSERT_EQ(start.state(), GravityFitState::estimated);
  const double standing = start.scale();
  EXPECT_NEAR(standing, 4e-4, 1e-9);
  for (int k = 0; k < 40; ++k) start.add({gamma * (1.0 + 4e-4) / (1.0 + standing), 0.3, 0.0}, 0.6);
  EXPECT_EQ(start.rejected(), 1);
  EXPECT_EQ(start.scale(), standing);
  // A false standstill in motion has a reference of its own: at a steady 0.65 m/s² (|f| is
  // 2.2·10⁻³ too long) it is shorter than 10 s and never counts, or longer and refused as a
  // scale that moved beyond 0.1 %.
  const Eigen::Vector3d accelerating(gamma * (1.0 + 4e-4) / (1.0 + standing), 0.65, 0.0);
  start.end_standstill();
  for (int k = 0; k < 12; ++k) start.add(accelerating, 0.6);
  EXPECT_EQ(start.rejected(), 1);
  start.end_standstill();
  for (int k = 0; k < 40; ++k) start.add(accelerating, 0.6);
  EXPECT_EQ(start.rejected(), 2);
  EXPECT_EQ(start.scale(), standing);
}

TEST(InPlaneScale, TheEngineScalesTheInPlaneOutputOnAHorizontalAxisAndKeepsIt) {
  Synth s;
  s.t_lock = 10.0;
  const double gamma = earth::normal_gravity(50.45 * deg_to_rad, 0.0);
  const double elevation = 1.0 * deg_to_rad, direction = 0.7;
  const double along = gamma * std::cos(elevation);
  s.f_body = {along * std::cos(direction), along * std::sin(direction), gamma * std::sin(elevation)};
  s.acc_scale = {9e-4, 3e-4};  // common 6e-4 (0.6 mg along gravity), difference modulated
  s.acc_z_bias = 0.01;         // 1 mg, unobservable here: e_z·tan(1°) = 0.017 mg stays
  RmOptions o = synth_site_options();
  const auto run = [&](const RmOptions& opt, Collect& c, const InstallationCalibration* saved = nullptr) {
    RmEngine eng(opt, c, saved);
    s.run(eng, 90.0);
    return std::make_pair(eng.status(), eng.installation());
  };
  // The mean body-frame force of the outputs after 60 s (whole revolutions average the
  // scales' difference, which turns at 2θ).
  const auto late_mean = [&](const Collect& c) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const Output& x : c.out) {
      if (!x.rm || to_seconds(x.t_ns) < s.t_start + 60.0) continue;
      sum += x.acc;
      ++n;
    }
    EXPECT_GT(n, 40);
    return Eigen::Vector3d(sum / std::max(n, 1));
  };
  Collect c;
  const auto [st, saved] = run(o, c);
  EXPECT_EQ(st.in_plane_scale_state, GravityFitState::estimated);
  // 6e-4, and what the unobservable e_z on the axial reading takes with it (e_z·f_z/(γ² − f_z²)).
  const double fz = gamma * std::sin(elevation);
  EXPECT_NEAR(st.in_plane_scale, 6e-4 + 0.01 * fz / (along * along), 5e-6);
  EXPECT_TRUE(c.has_event("in_plane_scale_estimated"));
  EXPECT_EQ(st.axial_acc_state, GravityFitState::unobservable);
  const double expected_error = -0.01 * std::tan(elevation);  // e_z·tan(elevation), m/s²
  EXPECT_NEAR(late_mean(c).head<2>().norm() - along, expected_error, 2e-5);

  RmOptions off = o;  // without it the whole common scale stays along gravity
  off.in_plane_scale = false;
  Collect c_off;
  const auto [st_off, saved_off] = run(off, c_off);
  EXPECT_EQ(st_off.in_plane_scale_state, GravityFitState::no_site);
  EXPECT_NEAR(late_mean(c_off).head<2>().norm() - along, 6e-4 * along, 5e-5);

  // Kept with the installation, and applied from the start of the next run.
  EXPECT_NEAR(saved.in_plane_scale, st.in_plane_scale, 1e-12);
  EXPECT_GT(saved.in_plane_scale_s, 5.0);
  Collect none;
  RmEngine next(o, none, &saved);
  EXPECT_EQ(next.status().in_plane_scale_state, GravityFitState::estimated);
  EXPECT_NEAR(next.status().in_plane_scale, st.in_plane_scale, 1e-12);
  // Turned off (or `paper`), the saved estimate is not applied, but it is not lost either.
  Collect kept;
  RmEngine unused(off, kept, &saved);
  EXPECT_EQ(unused.status().in_plane_scale_state, GravityFitState::no_site);
  EXPECT_NEAR(unused.installation().in_plane_scale, saved.in_plane_scale, 1e-15);
  EXPECT_EQ(unused.installation().in_plane_scale_s, saved.in_plane_scale_s);
}

TEST(InPlaneScale, TheEstimatesOwnStepIsNoMotion) {
  // A scale of 0.4 %: the first estimate moves the corrected in-plane force by 39 mg, beyond
  // the detector's still_force_m_s2 (30 mg), unless its standstill references move with it.
  Synth s;
  s.t_lock = 10.0;
  const double gamma = earth::normal_gravity(50.45 * deg_to_rad, 0.0);
  s.f_body = {gamma, 0.0, 0.0};
  s.acc_scale = {4e-3, 4e-3};
  RmOptions o = synth_site_options();
  Collect c;
  RmEngine eng(o, c);
  s.run(eng, 60.0);
  EXPECT_EQ(eng.status().in_plane_scale_state, GravityFitState::estimated);
  EXPECT_NEAR(eng.status().in_plane_scale, 4e-3, 2e-5);
  EXPECT_TRUE(c.has_event("vehicle_standing"));
  EXPECT_FALSE(c.has_event("vehicle_moving"));
}

}  // namespace
}  // namespace rimu::test
