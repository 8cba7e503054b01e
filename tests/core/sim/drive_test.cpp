// Driving ground vehicle: route, kinematics, standing, mountings, consistency of the truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/earth_model.hpp"
#include "core/sim/drive_profile.hpp"
#include "core/sim/ground_vehicle.hpp"
#include "core/sim/rotations.hpp"
#include "tests/core/sim/sim_test_support.hpp"
#include "core/sim/simulator.hpp"
#include "core/sim/vehicle_model.hpp"

namespace rimu::sim {
namespace {

VehicleOptions driving(DriveProfile profile) {
  VehicleOptions o;
  o.profile = profile;
  o.earth_rate = false;
  return o;
}

// Integrates the truth (ω_IB^B, f^B) on the rotating ellipsoid and compares with the model's
// attitude, velocity and position: the Earth and transport rates and the Coriolis and gravity
// terms taken at the model's own place and velocity (what the truth must be consistent with).
void check_consistency(const VehicleOptions& o, double start, double end, double max_angle, double max_dv,
                       double max_dpos = 1e-3) {
  const VehicleModel m(o, start, 7);
  const double h = 1e-3;
  Eigen::Quaterniond q(m.at(0.0).body_to_level);
  Eigen::Vector3d v = m.at(0.0).velocity, p = m.at(0.0).position;
  double worst_angle = 0.0, worst_dv = 0.0, worst_dpos = 0.0, max_speed = 0.0;
  VehicleState s0 = m.at(0.0);
  const double earth_on = o.earth_rate ? 1.0 : 0.0;
  auto w_il = [&](const VehicleState& s) -> Eigen::Vector3d {
    Eigen::Vector3d w = earth::earth_rate_level(s.position.x());
    w *= earth_on;
    w += earth::transport_rate(s.position.x(), s.position.z(), s.velocity);
    return w;
  };
  // ω_LB^B = ω_IB^B − C_L^B ω_IL^L; dv/dt = C f − (2ω_ie + ω_EL) × v − (0, 0, g).
  auto w_lb = [&](const VehicleState& s) { return Eigen::Vector3d(s.rate - s.body_to_level.transpose() * w_il(s)); };
  auto accel = [&](const VehicleState& s) -> Eigen::Vector3d {
    Eigen::Vector3d w_ie = earth::earth_rate_level(s.position.x());
    w_ie *= earth_on;
    const Eigen::Vector3d w_el = earth::transport_rate(s.position.x(), s.position.z(), s.velocity);
    Eigen::Vector3d a = s.body_to_level * s.specific_force;
    a -= (2.0 * w_ie + w_el).cross(s.velocity);
    a.z() -= m.gravity(s.position.x(), s.position.z());
    return a;
  };
  for (double t = 0.0; t < end - 0.5 * h; t += h) {
    const VehicleState sm = m.at(t + 0.5 * h), s1 = m.at(t + h);
    // RK4 on dq/dt = ½ q ⊗ (0, ω_LB^B).
    auto deriv = [](const Eigen::Quaterniond& a, const Eigen::Vector3d& w) {
      const Eigen::Quaterniond d = a * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
      return Eigen::Vector4d(0.5 * d.coeffs());
    };
    auto plus = [](const Eigen::Quaterniond& a, const Eigen::Vector4d& k, double f) {
      return Eigen::Quaterniond(Eigen::Vector4d(a.coeffs() + f * k));
    };
    const Eigen::Vector4d k1 = deriv(q, w_lb(s0));
    const Eigen::Vector4d k2 = deriv(plus(q, k1, 0.5 * h), w_lb(sm));
    const Eigen::Vector4d k3 = deriv(plus(q, k2, 0.5 * h), w_lb(sm));
    const Eigen::Vector4d k4 = deriv(plus(q, k3, h), w_lb(s1));
    q = Eigen::Quaterniond(Eigen::Vector4d(q.coeffs() + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4))).normalized();
    // Velocity and position: Simpson with the model's attitude and place.
    v += h / 6.0 * (accel(s0) + 4.0 * accel(sm) + accel(s1));
    p += h / 6.0 *
         (earth::position_rate(s0.position, s0.velocity) + 4.0 * earth::position_rate(sm.position, sm.velocity) +
          earth::position_rate(s1.position, s1.velocity));
    const double angle = Eigen::AngleAxisd(q.toRotationMatrix().transpose() * s1.body_to_level).angle();
    worst_angle = std::max(worst_angle, angle);
    worst_dv = std::max(worst_dv, (v - s1.velocity).norm());
    worst_dpos = std::max(worst_dpos, earth::level_offset(p, s1.position).norm());
    max_speed = std::max(max_speed, s1.speed);
    s0 = s1;
  }
  EXPECT_LT(worst_angle, max_angle);
  EXPECT_LT(worst_dv, max_dv);
  EXPECT_LT(worst_dpos, max_dpos);
  EXPECT_GT(max_speed, 3.0);  // it really drove
}

TEST(Drive, IntegratingTheTruthReproducesAttitudeAndVelocity) {
  // 1 kHz RK4 against the model: half a minute of each (the dev build runs it at -O1 under
  // the sanitizers: OPTIMISED in tests/CMakeLists.txt).
  check_consistency(driving(DriveProfile::drive), 5.0, 40.0, 1e-7, 1e-6);
  check_consistency(driving(DriveProfile::rough), 5.0, 35.0, 1e-5, 1e-5);
  VehicleOptions lateral = driving(DriveProfile::gentle);
  lateral.mounting = Mounting::lateral;
  lateral.attitude_deg = {1.0, -2.0, 30.0};  // on a slope, heading 30°
  check_consistency(lateral, 2.0, 32.0, 1e-7, 1e-6);
  VehicleOptions earth = driving(DriveProfile::drive);  // the Earth rate and Coriolis as well
  earth.earth_rate = true;
  earth.latitude_deg = -33.9;
  check_consistency(earth, 5.0, 40.0, 1e-7, 1e-6);
}

TEST(Drive, StandingMeansNoMotionAtAll) {
  VehicleOptions o = driving(DriveProfile::drive);
  o.earth_rate = true;
  const double start = 30.0 + 2.0 + 20.0;
  const VehicleModel m(o, start, 3);
  const VehicleModel still(VehicleOptions{}, 0.0, 3);  // profile none: a level standing vehicle
  const VehicleState ref = still.at(0.0);
  int standing_after_start = 0, moving = 0, stops = 0;
  bool was_standing = true;
  for (int i = 0; i < 60000; ++i) {  // 600 s at 100 Hz
    const double t = i * 0.01;
    const VehicleState s = m.at(t);
    ASSERT_GE(s.speed, 0.0) << t;
    if (t < start) {
      ASSERT_TRUE(s.standing) << t;
    }
    if (s.standing) {
      ASSERT_EQ(s.speed, 0.0) << t;
      ASSERT_TRUE(s.velocity.isZero(0.0)) << t;
      ASSERT_TRUE(s.rate_dot.isZero(0.0)) << t;
      // Heading and the road's slopes change from stop to stop; the vehicle feels exactly
      // gravity and the Earth rate at its attitude where it stands (the start place before it
      // first drives, level: exactly the fixed vehicle's).
      const Eigen::Matrix3d c_lb = s.body_to_level.transpose();
      if (t < start) {
        ASSERT_TRUE((s.body_to_level.col(2) - Eigen::Vector3d::UnitZ()).isZero(1e-15)) << t;
      } else {  // within the profile's grade and crossfall (2.5° and 1.5°, from their values at the start)
        ASSERT_GE(s.body_to_level(2, 2), std::cos(2.0 * (2.5 + 1.5) * deg_to_rad)) << t;
      }
      const double lat = s.position.x();
      const Eigen::Vector3d w_ie = Eigen::Vector3d(0.0, std::cos(lat), std::sin(lat)) * earth_rate;
      if (t < start) {
        ASSERT_EQ(s.position, ref.position) << t;
        ASSERT_TRUE((s.rate - c_lb * (ref.body_to_level * ref.rate)).isZero(1e-18)) << t;
        ASSERT_TRUE((s.specific_force - c_lb * Eigen::Vector3d(0, 0, test::start_gravity(o.latitude_deg))).isZero(1e-14)) << t;
      }
      ASSERT_TRUE((s.rate - c_lb * w_ie).isZero(1e-18)) << t;
      ASSERT_TRUE((s.specific_force - c_lb * Eigen::Vector3d(0, 0, m.gravity(lat, s.position.z()))).isZero(1e-14)) << t;
      if (t > start) ++standing_after_start;
      if (!was_standing) ++stops;
    } else {
      ++moving;
    }
    was_standing = s.standing;
  }
  EXPECT_GE(stops, 1);
  EXPECT_GT(standing_after_start, 1000);  // ≥ 10 s at lights
  EXPECT_GT(moving, 30000);
}

// The road's slopes (vehicle.terrain): the vehicle stands at a different tilt at each stop,
// climbs and descends along the way, and a level road (terrain 0) keeps every stop level.
TEST(Drive, TheRoadsSlopesTiltTheStandstillsAndLiftTheRoute) {
  auto stop_tilts = [](double terrain, double& height_span) {
    VehicleOptions o = driving(DriveProfile::drive);
    o.terrain = terrain;
    const VehicleModel m(o, 30.0, 5);
    std::vector<double> tilts;
    bool was_standing = true;
    double h_lo = 0.0, h_hi = 0.0;
    for (int i = 0; i < 60000; ++i) {  // 600 s at 100 Hz
      const VehicleState s = m.at(i * 0.01);
      h_lo = std::min(h_lo, s.position.z());
      h_hi = std::max(h_hi, s.position.z());
      if (s.standing && !was_standing) tilts.push_back(std::acos(std::min(1.0, s.body_to_level(2, 2))) * rad_to_deg);
      was_standing = s.standing;
    }
    height_span = h_hi - h_lo;
    return tilts;
  };
  double span = 0.0, level_span = 0.0;
  const std::vector<double> tilts = stop_tilts(1.0, span);
  const std::vector<double> level = stop_tilts(0.0, level_span);
  ASSERT_GE(tilts.size(), 3u);
  ASSERT_EQ(level.size(), tilts.size());  // the same route: the slopes move only the attitude and the height
  const auto [lo, hi] = std::minmax_element(tilts.begin(), tilts.end());
  EXPECT_GT(*hi - *lo, 0.5);  // stops at tilts that differ [°]
  EXPECT_LT(*hi, 2.0 * (2.5 + 1.5));
  EXPECT_GT(span, 5.0);  // it climbs [m]
  for (double x : level) EXPECT_LT(x, 1e-6);
  EXPECT_LT(level_span, 0.05);  // only the vibration's heave
}

TEST(Drive, ExplicitSegmentsStopAndStand) {
  VehicleOptions o;
  o.earth_rate = false;
  o.standstill_s = 0.0;
  o.segments = {{10.0, 1.5, 0.0, false},   // speeds up
                {10.0, 0.0, 10.0, false},  // turns left
                {40.0, -2.0, 0.0, true},   // brakes and stands
                {20.0, 1.0, 0.0, false},
                {30.0, -3.0, 0.0, false}};  // brakes through zero: clamps and stops
  const VehicleModel m(o, 5.0, 1);
  const double j = drive_params(o).jerk;
  double prev_a = 0.0, top = 0.0;
  for (int i = 0; i <= 130000; ++i) {  // 1 kHz
    const double t = i * 1e-3;
    const VehicleState s = m.at(t);
    ASSERT_GE(s.speed, 0.0) << t;
    ASSERT_LE(std::abs(s.jerk), j * (1 + 1e-12)) << t;
    ASSERT_LE(std::abs(s.accel - prev_a), j * 1e-3 + 1e-9) << t;  // no jumps, stops included
    prev_a = s.accel;
    top = std::max(top, s.speed);
    const bool expect_standing = t < 5.0 || (t > 50.0 && t < 65.0) || t > 105.0;  // braked by ~35 s, settled
    const bool expect_moving = (t > 6.0 && t < 25.0) || (t > 66.0 && t < 85.0);
    if (expect_standing) {
      ASSERT_TRUE(s.standing) << t;
    }
    if (expect_moving) {
      ASSERT_FALSE(s.standing) << t;
    }
    if (t > 16.5 && t < 24.9) {  // the turn, its yaw rate reached (1 s ramp at 10 °/s²), a little roll
      ASSERT_NEAR(s.rate.z(), 10.0 * deg_to_rad, 1e-3 * 10.0 * deg_to_rad) << t;
    }
  }
  // 10 s at 1.5 m/s² with 1 s jerk ramps up and (in the next segment) down: 1.5·10 = 15 m/s.
  EXPECT_NEAR(m.at(20.0).speed, 15.0, 1e-9);
  EXPECT_NEAR(top, 20.0, 1e-6);  // 20 s at 1 m/s² from standing
}

TEST(Drive, ProfilesStayWithinTheirLimits) {
  struct Case {
    DriveProfile p;
    double max_speed, max_accel, max_yaw_dps;
  };
  for (const Case c : {Case{DriveProfile::gentle, 14.5, 1.05, 5.1}, Case{DriveProfile::drive, 21.0, 3.05, 15.1},
                       Case{DriveProfile::rough, 17.0, 3.05, 15.1}}) {
    VehicleOptions o = driving(c.p);
    o.vibration = 0.0;
    o.road = 0.0;
    const VehicleModel m(o, 1.0, 11);
    const double j = drive_params(o).jerk;
    double top = 0.0, top_a = 0.0, top_r = 0.0, prev_a = 0.0;
    for (int i = 0; i < 40000; ++i) {  // 400 s at 100 Hz
      const VehicleState s = m.at(i * 0.01);
      ASSERT_GE(s.speed, 0.0);
      ASSERT_LE(std::abs(s.accel - prev_a), j * 0.01 + 1e-9) << i;
      prev_a = s.accel;
      top = std::max(top, s.speed);
      top_a = std::max(top_a, std::abs(s.accel));
      top_r = std::max(top_r, std::abs(s.rate.z()) * rad_to_deg);
    }
    EXPECT_LT(top, c.max_speed) << to_string(c.p);
    EXPECT_GT(top, 4.0) << to_string(c.p);
    EXPECT_LT(top_a, c.max_accel) << to_string(c.p);
    EXPECT_LT(top_r, c.max_yaw_dps) << to_string(c.p);
  }
}

TEST(Drive, MountingsPutTheAxisAlongTheVehicleAxes) {
  const double g = test::start_gravity();
  struct Case {
    Mounting m;
    Eigen::Vector3d f;        // level, standing
    Eigen::Vector3d forward;  // the vehicle's x in B
  };
  for (const Case& c : {Case{Mounting::vertical, {0, 0, g}, {1, 0, 0}}, Case{Mounting::lateral, {0, -g, 0}, {1, 0, 0}},
                        Case{Mounting::longitudinal, {-g, 0, 0}, {0, 0, 1}}}) {
    VehicleOptions o = driving(DriveProfile::drive);
    o.mounting = c.m;
    const VehicleModel m(o, 10.0, 2);
    const VehicleState s = m.at(5.0);
    ASSERT_TRUE(s.standing);
    EXPECT_EQ(s.specific_force, c.f) << to_string(c.m);  // gravity ⟂ z for lateral/longitudinal: exactly
    EXPECT_EQ(mounting_matrix(c.m).transpose() * Eigen::Vector3d::UnitX(), c.forward) << to_string(c.m);
    // Driving: the same motion, the platform frame turned by the mounting: f^B = C_V^B f^V.
    VehicleOptions ov = o;
    ov.mounting = Mounting::vertical;
    const VehicleModel vert(ov, 10.0, 2);
    for (double t : {10.5, 37.0, 80.0}) {
      const VehicleState a = m.at(t), b = vert.at(t);
      EXPECT_TRUE(a.specific_force.isApprox(mounting_matrix(c.m).transpose() * b.specific_force, 1e-12)) << t;
      EXPECT_TRUE(a.rate.isApprox(mounting_matrix(c.m).transpose() * b.rate, 1e-12)) << t;
    }
    EXPECT_GT(vert.at(10.5).specific_force.x(), 0.5 * vert.at(10.5).accel);  // pulling away
  }
}

TEST(Drive, SimulatorTruthCarriesStandingAndSpeed) {
  SimOptions o = test::quiet_options(40.0);
  o.vehicle.profile = DriveProfile::drive;
  o.vehicle.standstill_s = 10.0;  // drives from 1 + 0.5 + 10 s
  o.vehicle.mounting = Mounting::lateral;
  const test::Run a = test::run(o), b = test::run(o);
  PlatformGeometry geometry(o.platform);
  bool moved = false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const SimSample& s = a.samples[i];
    ASSERT_EQ(s.true_f, b.samples[i].true_f);  // deterministic
    ASSERT_EQ(s.gyr, b.samples[i].gyr);
    if (s.t_sim < 11.5) {  // locked, spin-up and standstill
      ASSERT_TRUE(s.standing) << s.t_sim;
      ASSERT_EQ(s.true_f, Eigen::Vector3d(0, -test::start_gravity(), 0));
    }
    if (!s.standing) moved = true;
    ASSERT_GE(s.speed, 0.0);
    // Ideal sensors, no lever arm: the output is exactly the truth seen from S.
    const Eigen::Matrix3d c_sb = geometry.sensor_to_body(s.angle);
    ASSERT_TRUE((c_sb * s.acc - s.true_f).isZero(1e-12)) << s.t_sim;
    ASSERT_TRUE((c_sb * s.gyr - s.platform_rate * Eigen::Vector3d::UnitZ() - s.true_w).isZero(1e-12)) << s.t_sim;
  }
  EXPECT_TRUE(moved);
  auto top = [](const test::Run& r) {
    double v = 0.0;
    for (const SimSample& s : r.samples) v = std::max(v, s.speed);
    return v;
  };
  EXPECT_GT(top(a), 3.0);
  // Another seed, another route.
  o.seed = 2;
  EXPECT_NE(top(test::run(o)), top(a));
}

TEST(Drive, ValidationNamesThePointer) {
  auto error = [](const SimOptions& o) {
    const Expected<void> ok = validate(o);
    return ok ? std::string("/") : ok.error().pointer;
  };
  SimOptions o;
  o.vehicle.standstill_s = -1.0;
  EXPECT_EQ(error(o), "/vehicle/standstill_s");
  o = SimOptions{};
  o.vehicle.segments = {{10.0, 1.0, 0.0, false}, {-1.0, 0.0, 0.0, false}};
  EXPECT_EQ(error(o), "/vehicle/segments/1/duration_s");
  o.vehicle.segments = {{10.0, std::nan(""), 0.0, false}};
  EXPECT_EQ(error(o), "/vehicle/segments/0/accel_mps2");
  o.vehicle.segments = {{10.0, 0.0, std::nan(""), false}};
  EXPECT_EQ(error(o), "/vehicle/segments/0/yaw_rate_dps");
  EXPECT_THROW(Simulator{o}, std::invalid_argument);
  o.vehicle.segments.clear();
  o.vehicle.profile = DriveProfile::gentle;
  o.vehicle.yaw_changes = {{50.0, 5.0}};
  EXPECT_EQ(error(o), "/vehicle/yaw_changes");
  o.vehicle.yaw_changes.clear();
  o.vehicle.jerk_mps3 = -2.0;
  EXPECT_EQ(error(o), "/vehicle/jerk_mps3");
  o.vehicle.jerk_mps3 = 0.0;
  o.vehicle.vibration = std::nan("");
  EXPECT_EQ(error(o), "/vehicle/vibration");
  o.vehicle.vibration = 1.0;
  o.vehicle.terrain = -0.5;
  EXPECT_EQ(error(o), "/vehicle/terrain");
  o.vehicle.terrain = 1.0;
  EXPECT_TRUE(validate(o).has_value());
}

}  // namespace
}  // namespace rimu::sim
