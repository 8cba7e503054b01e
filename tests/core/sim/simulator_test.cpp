// The whole simulator: device time and counters (wrap-around), determinism, what the sensors
// see on the platform, the truth, clipping.
#include <gtest/gtest.h>

#include <cmath>

#include "core/imu_sample.hpp"
#include "core/sim/rotations.hpp"
#include "tests/core/sim/sim_test_support.hpp"

namespace rimu::sim {
namespace {

TEST(Simulator, SampleTimeFineAndPacketCounterWrap) {
  SimOptions o = test::quiet_options(3.0);
  o.output.sample_time_fine_start = 4294967295u - 10000u;  // wraps 1 s in
  o.output.packet_counter_start = 65500;                   // wraps after 36 samples
  const test::Run r = test::run(o);
  ASSERT_EQ(r.samples.size(), 300u);
  bool stf_wrapped = false, pc_wrapped = false;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const SimSample& s = r.samples[i];
    EXPECT_EQ(s.ticks, 4294967295ull - 10000ull + 100ull * i);
    EXPECT_EQ(s.sample_time_fine, static_cast<std::uint32_t>(s.ticks));
    EXPECT_EQ(s.t, static_cast<double>(s.ticks) / 10000.0);  // what a decoder computes
    EXPECT_EQ(s.packet_counter, static_cast<std::uint16_t>(65500 + i));
    if (i > 0) {
      stf_wrapped |= s.sample_time_fine < r.samples[i - 1].sample_time_fine;
      pc_wrapped |= s.packet_counter < r.samples[i - 1].packet_counter;
      EXPECT_GT(s.t, r.samples[i - 1].t);  // device time keeps increasing
    }
  }
  EXPECT_TRUE(stf_wrapped);
  EXPECT_TRUE(pc_wrapped);
  EXPECT_GT(r.samples.back().t, 4294967296.0 / 10000.0);
}

TEST(Simulator, FortyHertzSamplesEvery250Ticks) {
  SimOptions o = test::quiet_options(10.0);
  o.sensor.rate_hz = 40.0;
  Simulator sim(o);
  EXPECT_EQ(sim.sample_count(), 400u);
  SimStep step;
  std::uint64_t last = 0;
  for (int i = 0; sim.next(step); ++i) {
    if (i > 0) {
      EXPECT_EQ(step.sample.ticks - last, 250u);
    }
    last = step.sample.ticks;
  }
  // A rate that is not a whole number of ticks still lands on ticks, never drifting.
  o.sensor.rate_hz = 800.0;
  o.duration_s = 1.0;
  const test::Run r = test::run(o);
  ASSERT_EQ(r.samples.size(), 800u);
  EXPECT_EQ(r.samples[2].ticks, 25u);
  EXPECT_EQ(r.samples[799].ticks, 9988u);  // round(799 · 12.5)
}

TEST(Simulator, DeterministicPerSeed) {
  SimOptions o;  // defaults: every error on
  o.duration_s = 40.0;
  o.reed.miss_probability = 0.1;
  o.reed.spurious_rate_hz = 0.2;
  o.reed.bounce_s = 0.001;
  const test::Run a = test::run(o), b = test::run(o);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].gyr, b.samples[i].gyr);
    ASSERT_EQ(a.samples[i].acc, b.samples[i].acc);
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) ASSERT_EQ(a.edges[i].t_sim, b.edges[i].t_sim);
  o.seed = 2;
  const test::Run c = test::run(o);
  EXPECT_NE(a.samples[100].gyr, c.samples[100].gyr);
}

TEST(Simulator, GyroSeesVehicleRatePlusPlatformRate) {
  SimOptions o = test::quiet_options(8.0);
  o.vehicle.earth_rate = true;
  o.platform.mount_tilt_deg = 0.25;
  o.platform.ripple = {{1, 0.02, 0.0}};
  Simulator sim(o);
  PlatformGeometry geometry(o.platform);
  SimStep step;
  while (sim.next(step)) {
    const SimSample& s = step.sample;
    const Eigen::Matrix3d c_sb = geometry.sensor_to_body(s.angle);
    // The truth excludes the platform; the output is the truth seen from S plus θ̇ n_S.
    const Eigen::Vector3d expected = c_sb.transpose() * s.true_w + s.platform_rate * geometry.axis_in_sensor();
    ASSERT_TRUE(s.gyr.isApprox(expected, 1e-12)) << s.t;
    ASSERT_TRUE((c_sb * s.acc).isApprox(s.true_f, 1e-12)) << s.t;  // no lever arm
    const double lat = 50.45 * deg_to_rad;
    ASSERT_NEAR(s.true_w.z(), earth_rate * std::sin(lat), 1e-15);
  }
}

TEST(Simulator, TruthIsInThePlatformFrameWhateverTheTilt) {
  // A level standing vehicle, vertical axis: f^B = (0, 0, g) exactly for any sensor tilt, and the
  // tilt shows in the sensor frame only. White-noise sums use the same C_S^B = Rz(θ)·T.
  for (double tilt : {0.0, 0.25, 5.0}) {
    SimOptions o = test::quiet_options(4.0);
    o.platform.mount_tilt_deg = tilt;
    o.platform.mount_tilt_azimuth_deg = 30.0;
    o.sensor.gyro.noise_density_dps_rthz = {0.007, 0.007, 0.007};
    Simulator sim(o);
    PlatformGeometry geometry(o.platform);
    SimStep step;
    Eigen::Vector3d iw = Eigen::Vector3d::Zero();
    while (sim.next(step)) {
      const SimSample& s = step.sample;
      ASSERT_EQ(s.true_f, Eigen::Vector3d(0, 0, test::start_gravity())) << tilt;
      const Eigen::Matrix3d c_sb = geometry.sensor_to_body(s.angle);
      ASSERT_TRUE((c_sb * s.acc).isApprox(s.true_f, 1e-12)) << s.t;
      const Eigen::Vector3d w_b = c_sb * s.gyr - s.platform_rate * Eigen::Vector3d::UnitZ();
      iw += (w_b - s.true_w) / o.sensor.rate_hz;
      ASSERT_TRUE((iw - s.noise_w).isZero(1e-12)) << s.t;
    }
    if (tilt > 0.0) {
      // Standing at θ = 0 the sensor sees gravity tilted by τ.
      Simulator first(o);
      first.next(step);
      EXPECT_NEAR(std::acos(step.sample.acc.z() / step.sample.acc.norm()) * rad_to_deg, tilt, 1e-9);
    }
  }
}

TEST(Simulator, LeverArmAddsCentripetalAcceleration) {
  SimOptions o = test::quiet_options(5.0);
  o.platform.lever_arm_m = {0.004, 0.0, 0.0};
  const test::Run r = test::run(o);
  const SimSample& s = r.samples.back();  // 150 °/s steady
  const double w = 150.0 * deg_to_rad;
  EXPECT_NEAR(s.platform_rate, w, 1e-12);
  const Eigen::Vector3d g_s = rot_z(s.angle).transpose() * s.true_f;
  EXPECT_NEAR(s.acc.x() - g_s.x(), -w * w * 0.004, 1e-12);
  EXPECT_NEAR(s.acc.y() - g_s.y(), 0.0, 1e-12);
}

TEST(Simulator, ClippingSetsTheStatusBits) {
  SimOptions o = test::quiet_options(3.0);
  o.platform.rate_dps = 2100.0;       // beyond ±2000 °/s on z
  o.vehicle.gravity_mps2 = 17.0 * standard_gravity;  // beyond ±16 g on z
  const test::Run r = test::run(o);
  const SimSample& still = r.samples[10];
  EXPECT_EQ(still.status, status_bits::acc_clip_z | status_bits::clipping);
  const SimSample& fast = r.samples.back();
  EXPECT_EQ(fast.status, status_bits::acc_clip_z | status_bits::gyr_clip_z | status_bits::clipping);
  EXPECT_DOUBLE_EQ(fast.gyr.z(), 2000.0 * deg_to_rad);
  EXPECT_DOUBLE_EQ(fast.acc.z(), 16.0 * standard_gravity);
  const test::Run ok = test::run(test::quiet_options(3.0));
  for (const SimSample& s : ok.samples) ASSERT_EQ(s.status, 0u);
}

TEST(Simulator, NoiseTruthIsTheWhiteNoiseIntegralInTheBodyFrame) {
  // Only white noise on: the body-frame integral of (output − truth) is exactly nw / nf.
  SimOptions o = test::quiet_options(20.0);
  o.sensor.gyro.noise_density_dps_rthz = {0.007, 0.007, 0.007};
  o.sensor.acc.noise_density_ug_rthz = {120, 120, 120};
  o.platform.ripple = {{1, 0.02, 0.0}};
  const test::Run r = test::run(o);
  const double dt = 0.01;
  Eigen::Vector3d iw = Eigen::Vector3d::Zero(), ifa = Eigen::Vector3d::Zero();
  for (const SimSample& s : r.samples) {
    const Eigen::Matrix3d c_sb = rot_z(s.angle);
    const Eigen::Vector3d w_b = c_sb * s.gyr - s.platform_rate * Eigen::Vector3d::UnitZ();
    iw += (w_b - s.true_w) * dt;
    ifa += (c_sb * s.acc - s.true_f) * dt;
    ASSERT_TRUE((iw - s.noise_w).isZero(1e-12)) << s.t;
    ASSERT_TRUE((ifa - s.noise_f).isZero(1e-10)) << s.t;
  }
  // 20 s of 0.007 °/s/√Hz: ~0.03° per axis — not zero, not huge.
  EXPECT_GT(r.samples.back().noise_w.norm(), 1e-5);
  EXPECT_LT(r.samples.back().noise_w.norm(), 1e-2);
}

TEST(Simulator, DefaultRunShape) {
  SimOptions o;
  EXPECT_TRUE(validate(o).has_value());
  EXPECT_EQ(sample_count(o), 33000u);
  o.duration_s = 60.0;
  const test::Run r = test::run(o);
  ASSERT_EQ(r.samples.size(), 6000u);
  // Locked for 30 s at magnet 0: no platform rate, switch closed from the start.
  EXPECT_EQ(r.samples[2999].platform_rate, 0.0);
  EXPECT_EQ(r.samples[2999].angle, 0.0);
  ASSERT_FALSE(r.edges.empty());
  EXPECT_EQ(r.edges[0].kind, EdgeKind::initial);
  EXPECT_GT(r.edges[1].t_sim, 30.0);
  // 150 °/s ± 2 % ripple afterwards.
  for (std::size_t i = 3300; i < r.samples.size(); ++i) {
    EXPECT_NEAR(r.samples[i].platform_rate, 150.0 * deg_to_rad, 0.021 * 150.0 * deg_to_rad);
  }
  // 30 s turning, 2 of them ramping: (28·150 + 150)/90 ≈ 48 closures, plus the one at rest.
  EXPECT_NEAR(static_cast<double>(r.closures.size()), 49.0, 1.0);
}

}  // namespace
}  // namespace rimu::sim
