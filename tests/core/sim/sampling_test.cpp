// sensor.sampling (issue 19): mean samples are the interval means of the truth, their noise has
// the configured density, DeltaQ/DeltaV are the coning/sculling-compensated increments, the HR
// outputs are point values behind the group delay; point sampling is as before.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/sim/increment_sum.hpp"
#include "core/sim/platform_geometry.hpp"
#include "core/sim/platform_motion.hpp"
#include "core/sim/rotations.hpp"
#include "tests/core/sim/sim_test_support.hpp"

namespace rimu::sim {
namespace {

/// θ(t) of an independent, finer integration of the same platform (substeps 0.1 ms).
class ReferencePlatform {
 public:
  ReferencePlatform(const PlatformOptions& o, double until) : motion_(o, 1e-4) {
    states_.push_back(motion_.state());
    motion_.advance_to(until, [&](const PlatformState&, const PlatformState& b) { states_.push_back(b); });
  }
  PlatformState at(double t) const {
    auto it = std::lower_bound(states_.begin(), states_.end(), t,
                               [](const PlatformState& s, double x) { return s.t < x; });
    if (it == states_.begin()) return motion_.make_state(t, states_.front().theta);
    if (it == states_.end()) --it;
    return motion_.make_state(t, hermite_angle(*(it - 1), *it, t));
  }

 private:
  PlatformMotion motion_;
  std::vector<PlatformState> states_;
};

SimOptions spinning_options(double duration_s) {
  SimOptions o = test::quiet_options(duration_s);
  o.platform.ripple = {RippleHarmonic{1, 0.02, 0.0}, RippleHarmonic{3, 0.01, 40.0}};
  o.platform.mount_tilt_deg = 30.0;  // gravity turns in the sensor frame; the rate axis is fixed in S
  o.platform.mount_tilt_azimuth_deg = 20.0;
  o.vehicle.attitude_deg = {20.0, 0.0, 0.0};  // rolled: gravity has an in-plane part that turns in S
  o.sensor.sampling = Sampling::mean;
  return o;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle();
}

Eigen::Quaterniond quat(const Eigen::Vector4d& wxyz) { return {wxyz[0], wxyz[1], wxyz[2], wxyz[3]}; }

TEST(SimSampling, MeanIsTheIntervalMeanOfTheTruth) {
  const SimOptions o = spinning_options(4.0);
  const test::Run r = test::run(o);
  const ReferencePlatform ref(o.platform, 4.1);
  const PlatformGeometry geo(o.platform);
  const double dt = 1.0 / o.sensor.rate_hz;
  int checked = 0;
  for (const SimSample& s : r.samples) {
    if (s.t_sim < o.platform.locked_s + o.platform.ramp_s + dt) continue;  // smooth motion only
    const double t0 = s.t_sim - dt;
    // Gyro: the axis is fixed in S, so the mean is Δθ/dt · n_S.
    const Eigen::Vector3d w_mean = (ref.at(s.t_sim).theta - ref.at(t0).theta) / dt * geo.axis_in_sensor();
    // Accelerometer: Simpson over 400 panels of C_B^S(θ(t)) f^B.
    const int n = 400;
    Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      f_mean += w * geo.sensor_to_body(ref.at(t0 + dt * k / n).theta).transpose() * s.true_f;
    }
    f_mean /= 3.0 * n;
    ASSERT_LT((s.gyr - w_mean).norm(), 1e-9 * w_mean.norm()) << s.t_sim;
    ASSERT_LT((s.acc - f_mean).norm(), 1e-9 * f_mean.norm()) << s.t_sim;
    // The point value differs: the interval mean is really sampled.
    const Eigen::Vector3d f_point = geo.sensor_to_body(s.angle).transpose() * s.true_f;
    EXPECT_GT((s.acc - f_point).norm(), 1e-3 * f_point.norm());
    ++checked;
  }
  EXPECT_GT(checked, 200);
  // A standing vehicle: constant f^B (the quadrature of a constant, to its round-off).
  EXPECT_LT((r.samples.back().true_fm - r.samples.back().true_f).norm(), 1e-14 * r.samples.back().true_f.norm());
}

TEST(SimSampling, AMeanBelongsToItsIntervalsMidAngle) {
  // Horizontal axis, standing, 150 °/s at 100 Hz: gravity turns by Ω·dt = 1.5° per interval.
  SimOptions o = test::quiet_options(4.0);
  o.sensor.sampling = Sampling::mean;
  o.vehicle.mounting = Mounting::lateral;
  const test::Run r = test::run(o);
  const PlatformGeometry geo(o.platform);
  double at_stamp = 0.0, at_mid = 0.0;
  for (std::size_t i = 200; i < r.samples.size(); ++i) {
    const SimSample& s = r.samples[i];
    const double mid = 0.5 * (s.angle + r.samples[i - 1].angle);
    at_stamp = std::max(at_stamp, (s.acc - geo.sensor_to_body(s.angle).transpose() * s.true_f).norm());
    at_mid = std::max(at_mid, (s.acc - geo.sensor_to_body(mid).transpose() * s.true_f).norm());
  }
  const double g = r.samples.back().true_f.norm();
  const double half = 0.5 * 150.0 * deg_to_rad / o.sensor.rate_hz;  // 0.75°
  EXPECT_NEAR(at_stamp, g * std::sin(half), 1e-3 * g * std::sin(half));  // 12.8 mg at the stamp
  EXPECT_LT(at_mid, g * (2 * half) * (2 * half) / 24 * 1.01);  // the sinc shrink only: 0.03 mg
}

TEST(SimSampling, MeanNoiseHasTheConfiguredDensity) {
  SimOptions o = test::quiet_options(60.0);
  o.platform.locked_s = 100.0;  // standing still: the output is noise about a constant
  o.sensor.sampling = Sampling::mean;
  o.sensor.gyro.noise_density_dps_rthz = {0.007, 0.007, 0.007};
  o.sensor.acc.noise_density_ug_rthz = {120, 120, 120};
  const test::Run r = test::run(o);
  const double mean_f_z = [&] {
    double m = 0;
    for (const SimSample& s : r.samples) m += s.acc.z();
    return m / static_cast<double>(r.samples.size());
  }();
  double var_w = 0.0, var_f = 0.0;
  for (const SimSample& s : r.samples) {
    var_w += s.gyr.squaredNorm();
    var_f += s.acc.x() * s.acc.x() + s.acc.y() * s.acc.y() + (s.acc.z() - mean_f_z) * (s.acc.z() - mean_f_z);
  }
  const double n = 3.0 * static_cast<double>(r.samples.size());
  const double sigma_w = 0.007 * deg_to_rad * std::sqrt(o.sensor.rate_hz);
  const double sigma_f = 120e-6 * standard_gravity * std::sqrt(o.sensor.rate_hz);
  EXPECT_NEAR(std::sqrt(var_w / n) / sigma_w, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(var_f / n) / sigma_f, 1.0, 0.03);
}

/// A horizontal platform axis on a vehicle that yaws: the sensor's rate vector cones.
SimOptions coning_options(double duration_s) {
  SimOptions o = test::quiet_options(duration_s);
  o.sensor.sampling = Sampling::mean;
  o.vehicle.mounting = Mounting::lateral;
  o.vehicle.yaw_ramp_s = 0.5;
  o.vehicle.yaw_changes = {RateChange{0.5, 40.0}};
  o.output.items = {OutputItem::delta_q, OutputItem::delta_v};
  return o;
}

/// C_S^L of a sample: C_B^L · C_S^B(θ).
Eigen::Matrix3d sensor_to_level(const SimSample& s, const PlatformGeometry& geo) {
  return s.attitude * geo.sensor_to_body(s.angle);
}

TEST(SimSampling, DeltaQComposesToTheTrueRotationWhereRatesDoNot) {
  const SimOptions o = coning_options(4.0);
  const test::Run r = test::run(o);
  const PlatformGeometry geo(o.platform);
  const std::size_t a = 200, b = 300;  // one second of steady coning: 150 °/s ⟂ 40 °/s
  Eigen::Quaterniond composed = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_sum = Eigen::Vector3d::Zero();
  for (std::size_t i = a + 1; i <= b; ++i) {
    composed = composed * quat(r.samples[i].delta_q);
    rate_sum += r.samples[i].gyr / o.sensor.rate_hz;
  }
  // C_{S(b)}^{S(a)} from the truth.
  const Eigen::Quaterniond truth(sensor_to_level(r.samples[a], geo).transpose() * sensor_to_level(r.samples[b], geo));
  const Eigen::Quaterniond naive(Eigen::AngleAxisd(rate_sum.norm(), rate_sum.normalized()));
  const double err = angle_between(composed, truth), naive_err = angle_between(naive, truth);
  EXPECT_LT(err, 1e-8) << "naive " << naive_err;  // measured 1.0e-9 rad (naive 0.32 rad)
  EXPECT_GT(naive_err, 0.1);
}

TEST(SimSampling, DeltaVIsTheVelocityChangeInTheDocumentedFrame) {
  for (DeltaVFrame frame : {DeltaVFrame::end, DeltaVFrame::start}) {
    SimOptions o = coning_options(3.0);
    o.sensor.deltav_frame = frame;
    const test::Run r = test::run(o);
    const PlatformGeometry geo(o.platform);
    const double dt = 1.0 / o.sensor.rate_hz;
    double worst = 0.0, worst_other = 1.0;
    for (std::size_t i = 150; i < r.samples.size(); ++i) {
      // Standing in place: ∫ C_S^L f^S dt = (0, 0, g)·dt in L, in the frame at either end.
      const Eigen::Vector3d up(0.0, 0.0, r.samples[i].true_f.norm() * dt);
      const Eigen::Vector3d at_end = sensor_to_level(r.samples[i], geo).transpose() * up;
      const Eigen::Vector3d at_start = sensor_to_level(r.samples[i - 1], geo).transpose() * up;
      const Eigen::Vector3d& want = frame == DeltaVFrame::end ? at_end : at_start;
      const Eigen::Vector3d& other = frame == DeltaVFrame::end ? at_start : at_end;
      worst = std::max(worst, (r.samples[i].delta_v - want).norm() / up.norm());
      worst_other = std::min(worst_other, (r.samples[i].delta_v - other).norm() / up.norm());
    }
    EXPECT_LT(worst, 2e-7) << to_string(frame);  // measured 4.3e-8
    EXPECT_GT(worst_other, 1e-2) << to_string(frame);  // the frames differ by Ω·dt ≈ 2.6°
  }
}

TEST(SimSampling, IncrementsAreLosslessAtALowerOutputRate) {
  // The same internal integration (800 Hz, the same noise draws) output at 100 Hz and at
  // 10 Hz: ten composed 100 Hz increments are the 10 Hz one, ten means average to its mean.
  for (DeltaVFrame frame : {DeltaVFrame::end, DeltaVFrame::start}) {
    SimOptions fast = coning_options(3.0);
    fast.sensor.gyro = GyroOptions{};  // every default error on
    fast.sensor.acc = AccOptions{};
    fast.sensor.deltav_frame = frame;
    SimOptions slow = fast;
    slow.sensor.rate_hz = 10.0;
    const test::Run a = test::run(fast), b = test::run(slow);
    ASSERT_EQ(a.samples.size(), 10 * b.samples.size());
    for (std::size_t j = 1; j < b.samples.size(); ++j) {
      IncrementSum sum(frame);
      Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyr = Eigen::Vector3d::Zero();
      for (std::size_t i = 10 * j - 9; i <= 10 * j; ++i) {
        sum.add(a.samples[i].delta_q, a.samples[i].delta_v);
        acc += a.samples[i].acc / 10.0;
        gyr += a.samples[i].gyr / 10.0;
      }
      const SimSample& s = b.samples[j];
      ASSERT_EQ(a.samples[10 * j].t, s.t);
      EXPECT_LT(angle_between(quat(sum.delta_q()), quat(s.delta_q)), 1e-12) << j;
      EXPECT_LT((sum.delta_v() - s.delta_v).norm(), 1e-12 * s.delta_v.norm()) << j;
      EXPECT_LT((acc - s.acc).norm(), 1e-12 * s.acc.norm()) << j;
      EXPECT_LT((gyr - s.gyr).norm(), 1e-12 * s.gyr.norm()) << j;
    }
  }
}

TEST(SimSampling, HrOutputsArePointValuesBehindTheGroupDelay) {
  for (Sampling sampling : {Sampling::point, Sampling::mean}) {
    SimOptions o = spinning_options(3.0);
    o.sensor.sampling = sampling;
    o.sensor.hr_delay_s = 0.002;
    const test::Run r = test::run(o);
    const ReferencePlatform ref(o.platform, 3.1);
    const PlatformGeometry geo(o.platform);
    for (const SimSample& s : r.samples) {
      if (s.t_sim < 0.01) continue;
      const PlatformState p = ref.at(s.t_sim - 0.002);
      const Eigen::Vector3d w = p.rate * geo.axis_in_sensor();
      const Eigen::Vector3d f = geo.sensor_to_body(p.theta).transpose() * s.true_f;
      ASSERT_LT((s.gyr_hr - w).norm(), 1e-9) << to_string(sampling) << " " << s.t_sim;
      ASSERT_LT((s.acc_hr - f).norm(), 1e-9 * f.norm()) << to_string(sampling) << " " << s.t_sim;
    }
  }
  // No delay, point sampling: HR is the sample itself.
  SimOptions o = spinning_options(2.0);
  o.sensor.sampling = Sampling::point;
  for (const SimSample& s : test::run(o).samples) {
    ASSERT_EQ(s.acc_hr, s.acc);
    ASSERT_EQ(s.gyr_hr, s.gyr);
  }
}

TEST(SimSampling, ValidationNamesTheKey) {
  SimOptions o = test::quiet_options(2.0);
  o.sensor.sampling = Sampling::mean;
  o.sensor.internal_rate_hz = 400.0;
  ASSERT_FALSE(validate(o));
  EXPECT_EQ(validate(o).error().pointer, "/sensor/internal_rate_hz");
  o.sensor.internal_rate_hz = 850.0;
  ASSERT_FALSE(validate(o));
  EXPECT_EQ(validate(o).error().pointer, "/sensor/internal_rate_hz");
  o.sensor.internal_rate_hz = 1000.0;
  EXPECT_TRUE(validate(o));
  o.sensor.hr_delay_s = 0.01;  // one whole interval at 100 Hz
  ASSERT_FALSE(validate(o));
  EXPECT_EQ(validate(o).error().pointer, "/sensor/hr_delay_s");
  o.sensor.sampling = Sampling::point;
  o.sensor.hr_delay_s = 0.0;
  o.sensor.internal_rate_hz = 850.0;  // not used by point sampling
  EXPECT_TRUE(validate(o));
}

}  // namespace
}  // namespace rimu::sim
