// AxisAzimuth: where a horizontal axis points after the vehicle's turns, and the axial-bias
// filter's standstills reading the Earth's part there (a U-turn turns it by 2·ω_ie·cos φ).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/rm/axis_azimuth.hpp"
#include "core/rm/rm_engine.hpp"
#include "core/sim/simulator.hpp"
#include "core/units.hpp"
#include "tests/core/rm/synth.hpp"

namespace rimu {
namespace {

constexpr double kLat = 50.45 * deg_to_rad;

// The Earth's rate in B for a body whose x points up and whose z (the axis) points to
// azimuth az: ENU (east, north, up) → B.
Eigen::Vector3d earth_in_body(double az) {
  const Eigen::Vector3d w_enu(0.0, std::cos(kLat), std::sin(kLat));
  const Eigen::Vector3d z(std::sin(az), std::cos(az), 0.0), x(0.0, 0.0, 1.0);
  const Eigen::Vector3d y = z.cross(x);
  return Eigen::Vector3d(x.dot(w_enu), y.dot(w_enu), z.dot(w_enu)) * earth_rate;
}

TEST(AxisAzimuth, FollowsATurnAboutTheVerticalAndNotTheEarthsRotation) {
  AxisAzimuth a(kLat, 0.0);  // +z to the north
  EXPECT_FALSE(a.valid());
  const double dt = 0.01;
  // Standing before the vertical is known: the gyro sees only the Earth.
  for (int i = 0; i < 1000; ++i) a.add(earth_in_body(0.0) * dt, dt, true, false);
  a.set_vertical(Eigen::Vector3d(9.81, 0.0, 0.0));
  ASSERT_TRUE(a.valid());
  EXPECT_NEAR(a.azimuth(), 0.0, 1e-9);
  EXPECT_NEAR(a.earth_rate(), earth_rate * std::cos(kLat), 1e-12);
  // A left turn of 90° about up (+x) at 10 °/s: +z now points west.
  for (int i = 0; i < 900; ++i) a.add((Eigen::Vector3d(10.0 * deg_to_rad, 0, 0) + earth_in_body(0.0)) * dt, dt, true, true);
  EXPECT_NEAR(a.azimuth(), -std::numbers::pi / 2, 1e-5);
  EXPECT_NEAR(a.earth_rate(), 0.0, 1e-9);
  // Another 90°: south, the Earth's part reversed.
  for (int i = 0; i < 900; ++i) a.add(Eigen::Vector3d(10.0 * deg_to_rad, 0, 0) * dt, dt, true, true);
  EXPECT_NEAR(a.earth_rate(), -earth_rate * std::cos(kLat), 1e-9);
  // A pass-through output while standing is skipped; while moving it loses the azimuth.
  a.add(Eigen::Vector3d(0, 0, 2.6), 0.01, false, false);
  EXPECT_TRUE(a.valid());
  a.add(Eigen::Vector3d(0, 0, 2.6), 0.01, false, true);
  EXPECT_FALSE(a.valid());
}

TEST(AxisAzimuth, ATiltedStopTakesItsElevationAndItsVertical) {
  AxisAzimuth a(kLat, 0.5);
  // The axis 3° above the horizon: up has a +z part.
  const double el = 3.0 * deg_to_rad;
  a.set_vertical(Eigen::Vector3d(std::cos(el), 0.0, std::sin(el)) * 9.81);
  EXPECT_NEAR(a.earth_rate(), earth_rate * (std::sin(kLat) * std::sin(el) + std::cos(kLat) * std::cos(el) * std::cos(0.5)), 1e-12);
  // A rate about the tilted vertical is a turn; one about the axis (z) alone turns it by sin(el) of itself.
  a.add(Eigen::Vector3d(0, 0, 0.1), 1.0, true, true);
  EXPECT_NEAR(a.azimuth(), 0.5 - 0.1 * std::sin(el) + earth_rate * std::sin(kLat), 1e-12);
  a.set_vertical(Eigen::Vector3d(0, 0, 0));  // no direction: ignored
  EXPECT_TRUE(a.valid());
}

// The engine on the simulator: lateral axis (+z north), 60 s standing, a drive with a U-turn,
// a stop of 30 s. The sensor's axial bias is constant (no instability, no warm-up), so the
// filter's estimate after the last stop must agree with the one before the drive; read against
// the start's Earth part it moved by ≈ 2·ω_ie·cos φ (19 °/h) × the stop's gain.
TEST(AxisAzimuth, AStopAfterAUTurnLeavesTheAxialBiasWhereItWas) {
  sim::SimOptions so;
  so.vehicle.mounting = sim::Mounting::lateral;
  so.vehicle.standstill_s = 60.0;
  so.vehicle.road = 0.0;
  so.vehicle.vibration = 0.0;
  so.vehicle.segments = {{10.0, 1.0, 0.0, false},   // to 10 m/s
                         {18.0, 0.0, 10.0, false},  // a U-turn at 10 °/s
                         {40.0, -1.0, 0.0, true}};  // brakes and stands
  so.sensor.gyro.bias_instability_dph = {0, 0, 0};
  so.sensor.gyro.warmup_bias_dps = {0, 0, 0};
  so.sensor.gyro.g_sensitivity_dps_per_g.fill(0.0);
  so.sensor.gyro.noise_density_dps_rthz = {0.002, 0.002, 0.002};
  so.duration_s = so.platform.locked_s + so.platform.ramp_s + so.vehicle.standstill_s + 68.0;
  RmOptions o;
  o.mode = RmMode::increment;
  o.latitude_deg = 50.45;
  o.axis_azimuth_deg = 0.0;
  o.gyro_noise_density = 0.002 * deg_to_rad;
  test::Collect sink;
  RmEngine eng(o, sink);
  sim::Simulator sim(so);
  sim::SimStep step;
  const double drive_t = so.platform.locked_s + so.platform.ramp_s + so.vehicle.standstill_s;
  double bias_before = 0.0;
  bool have_before = false;
  while (sim.next(step)) {
    const sim::SimSample& s = step.sample;
    const double t0 = s.t - s.t_sim;  // device time of simulation time 0
    for (const sim::SimEdge& e : step.edges) eng.push_edge(ReedEdge{*from_seconds(t0 + e.t_sim), e.closed, 0});
    eng.push_sample(ImuSample{*from_seconds(s.t), s.acc, s.gyr, s.status, s.packet_counter, SampleKind::rates});
    if (!have_before && s.t_sim >= drive_t) {
      ASSERT_TRUE(eng.status().axial_bias_valid);
      bias_before = eng.status().axial_bias;
      have_before = true;
    }
  }
  eng.finish();
  ASSERT_TRUE(have_before);
  const RmStatus& st = eng.status();
  ASSERT_GE(st.axial_bias_updates, 2u) << "standstills before and after the drive";
  EXPECT_EQ(st.vehicle, VehicleState::standing);
  const double moved_dph = (st.axial_bias - bias_before) / deg_to_rad * 3600.0;
  EXPECT_LT(std::abs(moved_dph), 3.0) << "the U-turn's Earth part (19 °/h) was taken for bias";
}

}  // namespace
}  // namespace rimu
