// The moving-vehicle pieces of the core: VehicleDynamics, CouplingLearner, BiasTracker,
// AxialZupt, InstallationCalibration, and the engine with saved constants.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/rm/axial_zupt.hpp"
#include "core/rm/bias_tracker.hpp"
#include "core/rm/coupling_learner.hpp"
#include "core/rm/installation.hpp"
#include "core/rm/rm_engine.hpp"
#include "core/rm/vehicle_dynamics.hpp"
#include "tests/core/rm/synth.hpp"

namespace rimu {
namespace {

using test::Collect;
using test::kDeg;
using test::Synth;

// A segment of n body-frame samples: white noise of the configured densities at 100 Hz,
// plus `vib` times that noise again (vibration) and constant means.
SegmentMotion noisy_segment(std::mt19937_64& rng, const RmOptions& o, int n, double vib, int slot,
                            Eigen::Vector3d f = Eigen::Vector3d(0, 0, 9.81), Eigen::Vector3d w = Eigen::Vector3d::Zero()) {
  std::normal_distribution<double> n01;
  const double sg = o.gyro_noise_density * 10.0, sa = o.acc_noise_density * 10.0;  // σ = N·√(100 Hz)
  SegmentMotionSum sum;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d a = f, g = w;
    for (int k = 0; k < 3; ++k) {
      a(k) += sa * (n01(rng) + vib * n01(rng));
      g(k) += sg * (n01(rng) + vib * n01(rng));
    }
    sum.add(a, g);
  }
  SegmentMotion m = sum.result();
  m.has_means = true;
  m.has_axial = true;
  m.slot = slot;
  return m;
}

TEST(VehicleDynamics, QuietRevolutionsMeanStandingAndVibrationMeansMoving) {
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(7);
  EXPECT_EQ(vd.state(), VehicleState::unknown);
  for (int k = 0; k < 7; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
  EXPECT_EQ(vd.state(), VehicleState::unknown) << "two revolutions are needed";
  EXPECT_TRUE(vd.on_segment(noisy_segment(rng, o, 60, 0.0, 3)));
  EXPECT_EQ(vd.state(), VehicleState::standing);
  // 200 quiet segments: no false alarm from the noise itself.
  for (int k = 0; k < 200; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
  EXPECT_EQ(vd.state(), VehicleState::standing);
  EXPECT_EQ(vd.quiet_run(), 208);
  // Vibration of the noise's size again (variance ×2): moving at once.
  EXPECT_TRUE(vd.on_segment(noisy_segment(rng, o, 60, 1.0, 0)));
  EXPECT_EQ(vd.state(), VehicleState::moving);
  EXPECT_EQ(vd.quiet_run(), 0);
  EXPECT_GT(vd.last_ratio(), 1.5);
}

TEST(VehicleDynamics, SlowMotionShowsInTheMeans) {
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(8);
  // Each place in the revolution may have its own mean (θ-periodic effects): still quiet.
  auto f_at = [](int slot) { return Eigen::Vector3d(0.05 * slot, 0.0, 9.81 - 0.04 * slot); };
  for (int k = 0; k < 12; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4, f_at(k % 4)));
  ASSERT_EQ(vd.state(), VehicleState::standing);
  // A turn of 0.5 °/s: moving.
  vd.on_segment(noisy_segment(rng, o, 60, 0.0, 0, f_at(0), Eigen::Vector3d(0, 0, 0.5 * kDeg)));
  EXPECT_EQ(vd.state(), VehicleState::moving);
  for (int k = 1; k < 13; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4, f_at(k % 4)));
  ASSERT_EQ(vd.state(), VehicleState::standing);
  // Braking at 0.1 m/s² changes one place's mean: moving.
  vd.on_segment(noisy_segment(rng, o, 60, 0.0, 1, f_at(1) + Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_EQ(vd.state(), VehicleState::moving);
}

TEST(VehicleDynamics, ATurnAboutTheAxisIsForgottenOnceItEnds) {
  // Braking with the axis along the vehicle's lateral axis: the suspension's pitch swings
  // back at a few °/s, a turn about the axis (here 4 °/s for one segment). Once it ends,
  // standing follows after exactly `standstill_revs` quiet revolutions — the axial check
  // averages the revolution since the motion, not a running mean that still remembers the
  // braking (which kept the next three segments from counting as quiet).
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 12; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
  ASSERT_EQ(vd.state(), VehicleState::standing);
  const Eigen::Vector3d up(0, 0, 9.81);
  vd.on_segment(noisy_segment(rng, o, 60, 0.0, 0, up, Eigen::Vector3d(0, 0, 4.0 * kDeg)));
  EXPECT_EQ(vd.state(), VehicleState::moving);
  const int needed = static_cast<int>(o.standstill_revs * o.magnets);
  for (int k = 1; k < needed; ++k) {
    vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
    EXPECT_TRUE(vd.last_quiet()) << "segment " << k << " after the turn";
  }
  EXPECT_EQ(vd.state(), VehicleState::moving);
  vd.on_segment(noisy_segment(rng, o, 60, 0.0, needed % 4));
  EXPECT_EQ(vd.state(), VehicleState::standing);
  // A slow turn about the axis that lasts (0.6 °/s) is motion.
  for (int k = 0; k < 6; ++k)
    vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4, up, Eigen::Vector3d(0, 0, 0.6 * kDeg)));
  EXPECT_EQ(vd.state(), VehicleState::moving);
}

TEST(VehicleDynamics, WithTheMagnetsKnownASegmentsOwnAxialTurnIsMotion) {
  // Right after motion there is no standstill reference yet; with the magnet angles known a
  // single segment's axial mean is checked like the in-plane rates (still_rate_rad_s).
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(12);
  const Eigen::Vector3d up(0, 0, 9.81), turn(0, 0, 0.5 * kDeg);
  auto known = [&](int slot, const Eigen::Vector3d& w) {
    SegmentMotion m = noisy_segment(rng, o, 60, 0.0, slot, up, w);
    m.magnets_known = true;
    return m;
  };
  for (int k = 0; k < 8; ++k) vd.on_segment(known(k % 4, Eigen::Vector3d::Zero()));
  ASSERT_EQ(vd.state(), VehicleState::standing);
  vd.on_segment(noisy_segment(rng, o, 60, 3.0, 0));  // vibration: moving, references gone
  ASSERT_EQ(vd.state(), VehicleState::moving);
  vd.on_segment(known(1, turn));
  EXPECT_FALSE(vd.last_quiet()) << "0.5 °/s about the axis in one segment";
  // Without known magnets the same segment can only be judged over a revolution.
  VehicleDynamics blind(o);
  blind.set_sample_interval(0.01);
  blind.on_segment(noisy_segment(rng, o, 60, 0.0, 1, up, turn));
  EXPECT_TRUE(blind.last_quiet());
}

TEST(VehicleDynamics, TheAxialCalibrationArrivingIsNotATurn) {
  // Before the axial scale is known the axial means carry its error (0.15 % of 150 °/s); the
  // standstill's references made then must not be compared with the calibrated means.
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(13);
  const Eigen::Vector3d up(0, 0, 9.81), scale_error(0, 0, 0.004);
  for (int k = 0; k < 12; ++k) {
    SegmentMotion m = noisy_segment(rng, o, 60, 0.0, k % 4, up, scale_error);
    m.has_axial = false;
    vd.on_segment(m);
  }
  ASSERT_EQ(vd.state(), VehicleState::standing);
  for (int k = 0; k < 12; ++k) {
    vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
    EXPECT_TRUE(vd.last_quiet()) << "segment " << k << " after the axial calibration";
  }
  EXPECT_EQ(vd.state(), VehicleState::standing);
}

TEST(VehicleDynamics, LockedNoiseSetsTheStandingLevel) {
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01;
  // A sensor 1.7× noisier than configured, measured while the platform was locked.
  const double k = 1.7;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d a(0, 0, 9.81), g = Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j) {
      a(j) += k * o.acc_noise_density * 10.0 * n01(rng);
      g(j) += k * o.gyro_noise_density * 10.0 * n01(rng);
    }
    vd.add_locked(a, g);
  }
  // Segments of that sensor (noise ×1.7 = the configured noise plus vibration 1.37×).
  for (int s = 0; s < 40; ++s) vd.on_segment(noisy_segment(rng, o, 60, std::sqrt(k * k - 1.0), s % 4));
  EXPECT_EQ(vd.state(), VehicleState::standing);
}

TEST(VehicleDynamics, StrongVibrationIsRough) {
  RmOptions o;
  VehicleDynamics vd(o);
  vd.set_sample_interval(0.01);
  std::mt19937_64 rng(10);
  for (int k = 0; k < 20; ++k) vd.on_segment(noisy_segment(rng, o, 60, 8.0, k % 4));
  EXPECT_TRUE(vd.rough());
  for (int k = 0; k < 40; ++k) vd.on_segment(noisy_segment(rng, o, 60, 0.0, k % 4));
  EXPECT_FALSE(vd.rough());
}

// A window solution as BiasEstimator gives it (no sums: the joint fit is skipped).
BiasSolution window(std::uint64_t first, std::uint64_t last, double u, const Eigen::Vector2d& b3) {
  BiasSolution s;
  s.valid = true;
  s.first_seg = first;
  s.last_seg = last;
  s.ref_g = u;
  s.gamma_g = 0.0;
  s.gyr_b3 = b3;
  s.acc_z_b3 = 9.8 + b3.x() / 100.0;  // the axial force, averaged as the biases are
  return s;
}

/// The spread (population std) over 2 s blocks of RM outputs from `from` on of each block's
/// mean error against a constant body-frame truth (f, w): what `rimuctl eval --block 2`
/// reports, on Synth's noiseless streams.
struct TiltBlockSpread {
  Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyr = Eigen::Vector3d::Zero();
  int blocks = 0;
};
TiltBlockSpread tilt_block_spread(const std::vector<Output>& out, double from, const Eigen::Vector3d& f,
                                  const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 6, 1> block = Eigen::Matrix<double, 6, 1>::Zero(), sum = block, sum2 = block;
  double tau = 0.0;
  TiltBlockSpread r;
  for (const Output& x : out) {
    if (!x.rm || to_seconds(x.t_ns) < from) continue;
    block.head<3>() += x.dv - f * x.dt;
    block.tail<3>() += x.dth - w * x.dt;
    tau += x.dt;
    if (tau >= 2.0 - 1e-9) {
      sum += block / tau;
      sum2 += (block / tau).cwiseAbs2();
      ++r.blocks;
      block.setZero();
      tau = 0.0;
    }
  }
  if (r.blocks == 0) return r;
  const Eigen::Matrix<double, 6, 1> mean = sum / r.blocks;
  const Eigen::Matrix<double, 6, 1> sd = (sum2 / r.blocks - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  r.acc = sd.head<3>();
  r.gyr = sd.tail<3>();
  return r;
}

/// An engine fed a Synth stream of point samples, `continuous` outputs, left unfinished (the
/// status is the stream's end's).
struct ContinuousSynthRun {
  Collect c;
  RmEngine eng;
  ContinuousSynthRun(const Synth& s, double duration) : eng(options(), c) { s.run(eng, duration, nullptr, false); }
  static RmOptions options() {
    RmOptions o;
    o.sampling = Sampling::point;
    o.mode = RmMode::continuous;
    return o;
  }
};

TEST(CouplingLearner, FromTheLockAcrossAMotionUntilTheLockAges) {
  RmOptions o;
  CouplingLearner cl(o);
  const Eigen::Vector2d bias(0.003, -0.001), c(0.0044, -0.002);
  cl.set_lock(bias, 30.0, 30.0);
  EXPECT_FALSE(cl.valid());
  ASSERT_TRUE(cl.add_standing_window(window(1, 4, 2.618, bias + c * 2.618), 35.0));
  EXPECT_NEAR((cl.c() - c).norm(), 0.0, 1e-12);
  EXPECT_EQ(cl.source(), RmCause::from_lock);
  EXPECT_FALSE(cl.confident());
  EXPECT_STRNE(cl.waiting_for(), "");
  // An overlapping window adds nothing.
  EXPECT_FALSE(cl.add_standing_window(window(3, 6, 2.618, bias), 36.0));
  ASSERT_TRUE(cl.add_standing_window(window(5, 8, 2.60, bias + c * 2.60), 38.0));
  EXPECT_EQ(cl.revs(), 2);
  // The vehicle moved (the caller adds no window for it) and stands again: the lock still
  // describes the bias, the learning goes on to confidence.
  ASSERT_TRUE(cl.add_standing_window(window(13, 16, 2.618, bias + c * 2.618), 50.0));
  ASSERT_TRUE(cl.add_standing_window(window(17, 20, 2.63, bias + c * 2.63), 52.0));
  EXPECT_EQ(cl.revs(), 4);
  EXPECT_TRUE(cl.confident());
  EXPECT_STREQ(cl.waiting_for(), "");
  EXPECT_NEAR((cl.c() - c).norm(), 0.0, 1e-12);
  // Once the lock has aged (coupling_lock_max_s) a changed bias is not taken for coupling.
  EXPECT_FALSE(cl.add_standing_window(window(21, 24, 2.618, bias + Eigen::Vector2d(0.01, 0.01)), 30.0 + 121.0));
  EXPECT_NEAR((cl.c() - c).norm(), 0.0, 1e-12);
  // A saved value does not replace the lock's.
  cl.load(Eigen::Vector2d(0.01, 0.01), 100);
  EXPECT_NEAR((cl.c() - c).norm(), 0.0, 1e-12);
}

TEST(CouplingLearner, ALockThatAgedTooSoonLeavesItToTheRipple) {
  RmOptions o;
  CouplingLearner cl(o);
  const Eigen::Vector2d bias(0.003, -0.001), c(0.0044, -0.002);
  cl.set_lock(bias, 30.0, 30.0);
  ASSERT_TRUE(cl.add_standing_window(window(1, 4, 2.618, bias + c * 2.618), 35.0));
  // A long drive, then a standstill after the lock's reference aged: the ripple-based fit
  // takes the standing revolutions; the lock's c holds until it has 32 of them.
  EXPECT_FALSE(cl.add_standing_window(window(101, 104, 2.618, bias + c * 2.618), 400.0));
  EXPECT_EQ(cl.source(), RmCause::from_lock);
  EXPECT_FALSE(cl.confident());
  EXPECT_STREQ(cl.waiting_for(), "standing revolutions with the rate's ripple");
}

TEST(CouplingLearner, SavedConstantsWithoutALock) {
  RmOptions o;
  CouplingLearner cl(o);
  cl.load(Eigen::Vector2d(0.004, 0.001), 50);
  EXPECT_TRUE(cl.valid());
  EXPECT_TRUE(cl.loaded());
  EXPECT_EQ(cl.revs(), 50);
  cl.load(Eigen::Vector2d(NAN, 0.0), 50);  // refused
  EXPECT_NEAR(cl.c().x(), 0.004, 1e-15);
}

TEST(BiasTracker, AveragesStandingWindowsAndHoldsWhileMoving) {
  BiasTracker t(2, 4);  // memory: 8 windows
  const Eigen::Vector2d c(0.004, 0.0);
  // Before any standing window: the plain mean of every window.
  t.add(window(1, 4, 2.6, Eigen::Vector2d(1.0, 0.0)), false);
  t.add(window(2, 5, 2.6, Eigen::Vector2d(3.0, 0.0)), false);
  EXPECT_NEAR(t.gyr_b0(Eigen::Vector2d::Zero()).x(), 2.0, 1e-12);
  EXPECT_FALSE(t.standing_seen());
  // The first standing window replaces them; then a running mean up to the memory.
  t.add(window(3, 6, 2.6, Eigen::Vector2d(10.0, 0.0)), true);
  EXPECT_NEAR(t.gyr_b0(Eigen::Vector2d::Zero()).x(), 10.0, 1e-12);
  t.add(window(4, 7, 2.6, Eigen::Vector2d(12.0, 0.0)), true);
  EXPECT_NEAR(t.gyr_b0(Eigen::Vector2d::Zero()).x(), 11.0, 1e-12);
  // Moving windows are held off.
  t.add(window(5, 8, 2.6, Eigen::Vector2d(100.0, 0.0)), false);
  EXPECT_NEAR(t.gyr_b0(Eigen::Vector2d::Zero()).x(), 11.0, 1e-12);
  EXPECT_NEAR(t.acc_axial(), 9.8 + 0.11, 1e-12);
  // The bias at zero rate for a coupling c: b3 − c·u.
  EXPECT_NEAR(t.gyr_b0(c).x(), 11.0 - 0.004 * 2.6, 1e-12);
  // Past the memory each window weighs 1/8.
  for (int k = 0; k < 200; ++k) t.add(window(10 + k, 13 + k, 2.6, Eigen::Vector2d(20.0, 0.0)), true);
  t.add(window(300, 303, 2.6, Eigen::Vector2d(28.0, 0.0)), true);
  EXPECT_NEAR(t.gyr_b0(Eigen::Vector2d::Zero()).x(), 21.0, 1e-9);
  EXPECT_NEAR(t.acc_axial(), 9.8 + 0.21, 1e-9);
}

TEST(AxialZupt, FollowsTheStandingRateAndFallsBackToItsOffsetWhileMoving) {
  RmOptions o;  // MTi-1: N 0.007 °/s/√Hz, 10 °/h bias instability (σ 16 °/h), τ 30 s
  AxialZupt z(o);
  const double r = 2e-5;  // bias left over, steady [rad/s]
  double t = 0.0;
  for (int k = 0; k < 500; ++k) {  // 300 s standing, 0.6 s segments
    t += 0.6;
    z.predict(t);
    ASSERT_TRUE(z.update(r, 0.6));
  }
  EXPECT_NEAR(z.correction(), r, 1e-6);  // the offset and the GM part still share it
  // A stop that reads 5e-5 more for 12 s, then 150 s of driving (5τ): the Gauss–Markov part
  // the stop saw decays, the offset that 300 s of standing saw stays.
  for (int k = 0; k < 20; ++k) {
    t += 0.6;
    z.predict(t);
    ASSERT_TRUE(z.update(r + 5e-5, 0.6));
  }
  const double after_stop = z.correction();
  EXPECT_GT(after_stop, r + 3e-5) << "a stop's reading is taken at once";
  t += 150.0;
  z.predict(t);
  // (The offset walks a little, for a warm-up transient: it took some of the stop too.)
  EXPECT_LT(std::abs(z.correction() - r), 0.5 * std::abs(after_stop - r)) << "back toward the offset";
  EXPECT_GT(z.equivalent_window_s(), 0.0);
  EXPECT_EQ(z.rejected(), 0);
}

TEST(RmEngine, AControlPointFollowsThePlatformsRateProfileWhileTheBodyTurnsAboutTheAxis) {
  // A body that rolls about the platform axis (4 °/s at 1 Hz, 0.45 rad/s² at its peaks): the
  // gyro's angle is then not the platform's, and a closure's gyro-angle midpoint moves by
  // α·h²/(2ω²). The motor holds the rate relative to the body, but with 5 % of ripple the
  // closure is not symmetric in time either: its time midpoint lies Ω·r'·D²/8 off the
  // magnet (0.011° for 10° closures). Along the learned profile the centre is neither.
  // Measured misfit: gyro midpoint 0.024°, time midpoint 0.011°, along the profile 0.0003°.
  Synth s;
  s.t_lock = 10.0;
  s.closure_width = 10.0 * kDeg;
  s.ripple = 0.05;
  s.roll_amp = 4.0 * kDeg;
  s.roll_hz = 1.0;
  s.roll_from = s.t_start + 70.0;
  const ContinuousSynthRun r(s, 110.0);
  ASSERT_EQ(r.eng.status().vehicle, VehicleState::moving);
  EXPECT_TRUE(r.c.has_event("vehicle_moving"));
  ASSERT_TRUE(r.eng.status().profile_valid);
  const double misfit = r.eng.status().platform_misfit_rad;
  EXPECT_GT(misfit, 0.0);
  EXPECT_LT(misfit, 0.002 * kDeg) << misfit / kDeg << "°";
}

TEST(RmEngine, TheAxialGyroLosesTheTiltsShareOfTheBodysRateAcrossTheAxis) {
  // A sensor tilted 0.5° on the platform: its z axis leans −c into the plane, and reads
  // ω_z − c·ω_S,xy. Standing, ω_S,xy is the Earth's rate turning with the platform; on a road
  // rolling 5 °/s across the axis at 0.7 Hz (beside the platform's 0.42 Hz) the share is
  // 0.044 °/s, and no revolution averages it. The coupling c that the in-plane gyros give
  // is the same tilt. Measured: the spread of 2 s blocks of the axial error 31.9 °/h
  // uncorrected, 0.03 °/h with it.
  Synth s;
  s.t_lock = 10.0;
  s.tilt = {0.0076, -0.0043};  // 0.5° towards azimuth −29.5°
  s.sway_amp = 5.0 * kDeg;
  s.sway_from = s.t_start + 70.0;
  const ContinuousSynthRun r(s, 120.0);
  ASSERT_EQ(r.eng.status().vehicle, VehicleState::moving);
  // From 10 s into the sway (the axial bias held while moving is a constant here, not the
  // tilt's: the spread leaves it out).
  const TiltBlockSpread b = tilt_block_spread(r.c.out, s.sway_from + 10.0, s.f_body, s.w_body);
  ASSERT_GE(b.blocks, 15);
  EXPECT_LT(b.gyr.z(), 0.5 * kDeg / 3600.0) << b.gyr.z() / kDeg * 3600.0 << " °/h";
}

TEST(RmEngine, TheInPlaneAccelerometersLoseTheTiltsShareOfAChangingAxialForce) {
  // The same tilt leans x/y into the axis: they read c·f_z. Standing, f_z is constant and its
  // share sits in the bias; a horizontal axis's braking and cornering change it (here
  // ±3 m/s² at 0.3 Hz: 2.7 mg in S, turning in the body frame). The correction takes the
  // change against the bias windows' axial force. Measured: the worse axis's spread of 2 s
  // blocks 0.89 mg uncorrected, 0.0009 mg with it.
  Synth s;
  s.t_lock = 10.0;
  s.tilt = {0.0076, -0.0043};
  s.surge_amp = 3.0;
  s.surge_from = s.t_start + 70.0;
  const ContinuousSynthRun r(s, 120.0);
  ASSERT_TRUE(r.eng.status().coupling_valid);
  const TiltBlockSpread b = tilt_block_spread(r.c.out, s.surge_from + 10.0, s.f_body, s.w_body);
  ASSERT_GE(b.blocks, 15);
  const double spread = b.acc.head<2>().maxCoeff();
  EXPECT_LT(spread, 0.01e-3 * 9.81) << spread / 9.81e-3 << " mg";
}

TEST(AxialZupt, RefusesATurnTheDetectorMissed) {
  RmOptions o;
  AxialZupt z(o);
  z.predict(0.0);
  z.predict(0.6);
  EXPECT_FALSE(z.update(0.0087, 0.6)) << "0.5 °/s";
  EXPECT_EQ(z.rejected(), 1);
  EXPECT_EQ(z.correction(), 0.0);
  EXPECT_FALSE(z.update(std::nan(""), 0.6));
  EXPECT_FALSE(z.update(1e-5, 0.0));
  EXPECT_TRUE(z.update(1e-5, 0.6)) << "within the noise";
  // Back to the prior.
  z.reset();
  EXPECT_EQ(z.correction(), 0.0);
}

TEST(InstallationCalibration, ValidateNamesTheField) {
  InstallationCalibration c;
  c.magnets = 4;
  c.magnet_revs = 3;
  for (int k = 0; k < 4; ++k) c.magnet_angles[static_cast<std::size_t>(k)] = k * std::numbers::pi / 2;
  c.coupling_revs = 10;
  c.gyr_coupling = {0.004, 0.0};
  EXPECT_TRUE(c.validate(4));
  EXPECT_NE(c.validate(8).error().text().find("magnets"), std::string::npos);
  c.magnet_angles[2] += 0.5;
  EXPECT_NE(c.validate(4).error().text().find("magnet_angles/2"), std::string::npos);
  c.magnet_angles[2] -= 0.5;
  c.gyr_coupling = {NAN, 0.0};
  EXPECT_NE(c.validate(4).error().text().find("gyr_coupling"), std::string::npos);
  c.gyr_coupling = {0.0, 0.0};
  c.axial_scale_revs = 8;
  c.axial_scale = 0.2;
  EXPECT_NE(c.validate(4).error().text().find("axial_scale"), std::string::npos);
}

RmOptions increment() {
  RmOptions o;
  o.sampling = Sampling::point;  // Synth's samples are values at their time
  o.mode = RmMode::increment;
  return o;
}

TEST(RmEngine, SavedConstantsApplyFromTheStart) {
  Synth s;
  s.ripple = 0.02;
  s.tilt = {0.0044, -0.003};
  s.magnet_offset = {0, 0.5 * kDeg, -0.4 * kDeg, 0.3 * kDeg};
  s.gyr_z_scale = 0.001;
  InstallationCalibration saved;
  {
    Collect c;
    RmEngine first(increment(), c);
    s.run(first, 90.0);
    saved = first.installation();
  }
  EXPECT_GT(saved.magnet_revs, 10);
  EXPECT_EQ(saved.axial_scale_revs, 8);
  EXPECT_GT(saved.coupling_revs, 4);
  EXPECT_NEAR(saved.axial_scale, 0.001, 1e-7);
  ASSERT_TRUE(saved.validate(4));
  // The next start: the constants hold before any revolution is complete.
  Collect none;
  RmEngine next(increment(), none, &saved);
  EXPECT_TRUE(next.status().calibration_loaded);
  EXPECT_TRUE(next.status().coupling_valid);
  EXPECT_NEAR(next.status().axial_scale, 0.001, 1e-7);
  EXPECT_NEAR(next.status().magnet_angles[1], 90.5 * kDeg, 1e-6);
  // A foreign file (other magnet count) is not applied.
  InstallationCalibration foreign = saved;
  foreign.magnets = 8;
  RmEngine other(increment(), none, &foreign);
  EXPECT_FALSE(other.status().calibration_loaded);
}

TEST(RmEngine, StructuredEventsCarryTheirFields) {
  Synth s;
  s.gyr_z_scale = 0.001;
  Collect c;
  RmEngine eng(increment(), c);
  s.run(eng, 90.0);
  bool bias = false, cal = false, coupling = false;
  for (const RmEvent& e : c.ev) {
    if (e.kind == RmEventKind::axial_bias_estimated) {
      bias = true;
      EXPECT_TRUE(std::isfinite(e.value));
      EXPECT_GT(e.seconds, 1.0);
    }
    if (e.kind == RmEventKind::axial_calibrated) {
      cal = true;
      EXPECT_EQ(e.revs, 8);
      EXPECT_LT(e.t0, e.t1);
      EXPECT_NEAR(e.value2, 0.001, 1e-6);
    }
    if (e.kind == RmEventKind::coupling_learned) {
      coupling = true;
      EXPECT_EQ(e.cause, RmCause::from_lock);
    }
  }
  EXPECT_TRUE(bias && cal && coupling);
  EXPECT_EQ(eng.status().vehicle, VehicleState::standing);
  EXPECT_TRUE(eng.status().rm_good);
}

}  // namespace
}  // namespace rimu
