// The navigation yardstick's pieces: the Earth model (published WGS-84 values), the strapdown
// mechanisation on exact increments (standing and along a simulated drive) and the windows'
// scoring.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/earth_model.hpp"
#include "core/eval/nav_evaluation.hpp"
#include "core/eval/strapdown.hpp"
#include "tests/core/eval/simulated_drive.hpp"

namespace rimu::eval {
namespace {

TEST(EarthModel, NormalGravityMatchesPublishedValues) {
  // NIMA TR8350.2 (WGS-84): γ_e, γ_p; at 45° the GRS-80 series
  // γ_e (1 + 0.0052790414 s² + 0.0000232718 s⁴ + 0.0000001262 s⁶ + 0.0000000007 s⁸).
  EXPECT_NEAR(earth::normal_gravity(0.0, 0.0), 9.7803253359, 1e-10);
  EXPECT_NEAR(earth::normal_gravity(90.0 * deg_to_rad, 0.0), 9.8321849378, 1e-9);
  EXPECT_NEAR(earth::normal_gravity(-90.0 * deg_to_rad, 0.0), 9.8321849378, 1e-9);
  const double s2 = 0.5;
  EXPECT_NEAR(earth::normal_gravity(45.0 * deg_to_rad, 0.0),
              9.7803253359 * (1 + 0.0052790414 * s2 + 0.0000232718 * s2 * s2 + 0.0000001262 * s2 * s2 * s2 +
                              0.0000000007 * s2 * s2 * s2 * s2),
              1e-8);
  EXPECT_NEAR(earth::somigliana_k, 0.00193185265241, 1e-13);
  EXPECT_NEAR(earth::m, 0.00344978650684, 1e-11);
  // Free air: about −3.086e-6 s⁻² near the surface.
  const double g0 = earth::normal_gravity(50.45 * deg_to_rad, 0.0);
  EXPECT_NEAR((earth::normal_gravity(50.45 * deg_to_rad, 1000.0) - g0) / 1000.0, -3.086e-6, 0.005e-6);
}

TEST(EarthModel, RadiiAndRates) {
  EXPECT_NEAR(earth::normal_radius(0.0), 6378137.0, 1e-6);
  EXPECT_NEAR(earth::meridian_radius(0.0), 6335439.327, 1e-3);
  EXPECT_NEAR(earth::normal_radius(90.0 * deg_to_rad), 6399593.626, 1e-3);
  EXPECT_NEAR(earth::meridian_radius(90.0 * deg_to_rad), 6399593.626, 1e-3);
  EXPECT_DOUBLE_EQ(earth_rate, 7.292115e-5);
  const double lat = 50.45 * deg_to_rad;
  const Eigen::Vector3d w = earth::earth_rate_level(lat);
  EXPECT_DOUBLE_EQ(w.norm(), earth_rate);
  EXPECT_NEAR(w.z(), earth_rate * std::sin(lat), 1e-20);
  // Driving north at 20 m/s the level frame turns about east (−x) at v/(R_M + h).
  const Eigen::Vector3d t = earth::transport_rate(lat, 0.0, Eigen::Vector3d(0, 20, 0));
  EXPECT_NEAR(t.x(), -20.0 / earth::meridian_radius(lat), 1e-20);
  EXPECT_EQ(t.y(), 0.0);
  // 1e-5 rad of latitude is about 63.6 m north at 50°.
  const Eigen::Vector3d p0(lat, 0.0, 0.0), p1(lat + 1e-5, 0.0, 0.0);
  EXPECT_NEAR(earth::level_offset(p1, p0).y(), 1e-5 * earth::meridian_radius(lat), 1e-5);
}

TEST(Strapdown, RotationVectorRoundTrip) {
  const Eigen::Vector3d phi(0.3, -0.2, 1.1);
  EXPECT_TRUE(quaternion_rotation_vector(rotation_vector_quaternion(phi)).isApprox(phi, 1e-14));
  const Eigen::Vector3d tiny(1e-10, 2e-10, -3e-10);
  EXPECT_TRUE(quaternion_rotation_vector(rotation_vector_quaternion(tiny)).isApprox(tiny, 1e-12));
  EXPECT_TRUE(rotation_vector_quaternion(Eigen::Vector3d(0, 0, 0.5))
                  .isApprox(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())), 1e-15));
}

TEST(Strapdown, StandingStaysPut) {
  // A body tilted and turned, standing at 50.45° N: its exact increments are the Earth rate
  // and gravity in B. Two minutes at 100 Hz.
  const double lat = 50.45 * deg_to_rad;
  NavState s0;
  s0.pos = Eigen::Vector3d(lat, 0.2, 150.0);
  s0.att = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  NavEarth e;
  e.gravity_offset = -0.004;
  const Eigen::Matrix3d c_lb = s0.att.toRotationMatrix().transpose();
  const Eigen::Vector3d w = c_lb * earth::earth_rate_level(lat);
  const Eigen::Vector3d f = c_lb * Eigen::Vector3d(0, 0, e.gravity(lat, 150.0));
  Strapdown nav(s0, e);
  for (int i = 0; i < 12000; ++i) nav.update(w * 0.01, f * 0.01, 0.01);
  const Eigen::Matrix<double, 5, 1> err = nav_error_components(nav.state(), s0);
  EXPECT_LT(std::hypot(err[0], err[1]), 1e-4);
  EXPECT_LT(std::hypot(err[2], err[3]), 1e-5);
  EXPECT_LT(std::abs(err[4]), 1e-9);
  EXPECT_LT(std::abs(nav.state().pos.z() - 150.0), 1e-3);
  // Without the Earth rate in the mechanisation the same increments turn the heading by
  // Ω sin φ · T: the Earth rate is really taken out.
  NavEarth no_rate = e;
  no_rate.omega = 0.0;
  Strapdown wrong(s0, no_rate);
  for (int i = 0; i < 12000; ++i) wrong.update(w * 0.01, f * 0.01, 0.01);
  EXPECT_NEAR(nav_error_components(wrong.state(), s0)[4], earth_rate * std::sin(lat) * 120.0, 1e-4);
}

TEST(NavYardstick, ExactIncrementsOfADriveStayWithinCentimetres) {
  // 100 Hz truth of the `drive` profile (turns up to 15 °/s, 10–30 Hz vibration, road), windows
  // of 60 s every 5 s: the mechanisation on the truth's own exact increments (rimu-sim's "dth",
  // "dv"). Measured (seed 5): 0.6 mm, 0.06 mm/s, 1.7e-9 rad after 60 s; on the trapezoid of the 100 Hz samples
  // instead (which alias the vibration) 2.5 cm; with the Earth rate and Coriolis left out of
  // the mechanisation's Earth, 16.6 m.
  {
    const sim::Mounting m = sim::Mounting::vertical;
    const NavTruth truth = simulated_drive(50.45, m, 70.0);
    ASSERT_TRUE(truth.first_moving);
    const std::vector<double> starts = nav_window_starts(truth, *truth.first_moving, 5.0, 60.0, truth.t.back());
    ASSERT_GE(starts.size(), 1u);
    const NavSummary s = summarise_nav(evaluate_nav(truth_increments(truth), truth, starts, {30.0, 60.0}), 2);
    ASSERT_EQ(s.pos_h[1].n, starts.size());
    EXPECT_LT(s.pos_h[1].max, 0.005) << sim::to_string(m);
    EXPECT_LT(s.vel_h[1].max, 5e-4) << sim::to_string(m);
    EXPECT_LT(s.heading[1].max, 1e-7) << sim::to_string(m);
    NavTruth trapezoid = truth;
    trapezoid.dth.clear();
    trapezoid.dv.clear();
    const NavSummary tz = summarise_nav(evaluate_nav(truth_increments(trapezoid), trapezoid, starts, {60.0}), 1);
    EXPECT_LT(tz.pos_h[0].max, 0.1) << sim::to_string(m);
    // The transport rate and Coriolis left out of the mechanisation's Earth: the yardstick
    // sees it (the drive goes ~0.5 km at up to 20 m/s).
    NavTruth flat = truth;
    flat.earth.omega = 0.0;
    const NavSummary f = summarise_nav(evaluate_nav(truth_increments(flat), flat, starts, {60.0}), 1);
    EXPECT_GT(f.pos_h[0].max, 100.0 * s.pos_h[1].max) << sim::to_string(m);
  }
  // Southern hemisphere, the lateral mounting.
  const NavTruth south = simulated_drive(-33.9, sim::Mounting::lateral, 66.0);
  const std::vector<double> starts = nav_window_starts(south, *south.first_moving, 20.0, 60.0, south.t.back());
  const NavSummary s = summarise_nav(evaluate_nav(truth_increments(south), south, starts, {60.0}), 1);
  EXPECT_LT(s.pos_h[0].max, 0.005);  // measured 0.4 mm
}

TEST(NavYardstick, WhiteNoiseFloorIsDeterministicAndAboveTheTruth) {
  const NavTruth truth = simulated_drive(50.45, sim::Mounting::vertical, 40.0, false);
  const std::vector<NavIncrement> inc = truth_increments(truth);
  const Eigen::Vector3d ng = Eigen::Vector3d::Constant(0.007 * deg_to_rad), na = Eigen::Vector3d::Constant(120e-6 * 9.80665);
  const std::vector<NavIncrement> a = add_white_noise(inc, ng, na, 1), b = add_white_noise(inc, ng, na, 1);
  ASSERT_EQ(a.size(), inc.size());
  EXPECT_EQ(a[100].dth, b[100].dth);
  EXPECT_NE(a[100].dth, add_white_noise(inc, ng, na, 2)[100].dth);
  // σ of one angle increment: N·√dt.
  double sum2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum2 += (a[i].dth - inc[i].dth).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * a.size())), ng.x() * std::sqrt(0.01), 0.05 * ng.x() * std::sqrt(0.01));
  const std::vector<double> starts = {*truth.first_moving};
  const NavSummary exact = summarise_nav(evaluate_nav(inc, truth, starts, {30.0}), 1);
  const NavSummary noisy = summarise_nav(evaluate_nav(a, truth, starts, {30.0}), 1);
  EXPECT_GT(noisy.pos_h[0].max, 10.0 * exact.pos_h[0].max);
  EXPECT_GT(noisy.heading[0].max, 1e-5);
}

TEST(NavYardstick, WindowsAndErrors) {
  NavTruth truth;
  for (int i = 0; i <= 1000; ++i) {
    truth.t.push_back(10.0 + 0.1 * i);
    truth.state.push_back(NavState{});
  }
  // From 12 every 30 s, 60 s long, data to 110: starts at 12 and 42 only.
  const std::vector<double> s = nav_window_starts(truth, 12.0, 30.0, 60.0, 110.0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0], truth.t[20]);
  EXPECT_NEAR(s[1], 42.0, 1e-9);
  // 10 m east, 3 m/s north, 0.01 rad of heading.
  NavState a, b;
  a.pos = Eigen::Vector3d(0.5, 0.1, 0.0);
  b = a;
  b.pos.y() += 10.0 / (earth::normal_radius(0.5) * std::cos(0.5));
  b.vel.y() = 3.0;
  b.att = Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  const Eigen::Matrix<double, 5, 1> e = nav_error_components(b, a);
  EXPECT_NEAR(e[0], 10.0, 1e-6);
  EXPECT_NEAR(e[1], 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(e[3], 3.0);
  EXPECT_NEAR(e[4], 0.01, 1e-12);
}

}  // namespace
}  // namespace rimu::eval
