// What a sample means (RmOptions::sampling): an Xsens Acceleration/RateOfTurn below the
// internal rate is the mean over its output interval, stamped at its end. De-rotated with
// the angle at its stamp the output frame turns by Ω·dt/2 (g·sin 0.75° = 12.8 mg on a
// horizontal axis at 150 °/s and 100 Hz); at its mid-angle, with the mean's sinc undone, the
// error is gone (METHOD.md "What a real MTi-1 adds").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/rm/input_conditioner.hpp"
#include "core/units.hpp"
#include "synth.hpp"

namespace rimu::test {
namespace {

struct InPlane {
  double acc_mg = 0.0;   ///< |mean in-plane acc error| over the window
  double gyr_dph = 0.0;  ///< |mean in-plane gyro error|
  std::size_t outputs = 0;
};

InPlane run_window(double hz, RmMode mode, Sampling sampling) {
  Synth s;
  s.rate_hz = hz;
  s.t_lock = 10.0;
  s.f_body = {9.81, 0.0, 0.0};  // a horizontal axis: gravity in the plane
  s.w_body = {2e-4, -1e-4, 5e-5};
  s.ripple = 0.02;
  s.magnet_offset = {0, 0.5 * kDeg, -0.3 * kDeg, 0.2 * kDeg};
  s.mean_samples = true;
  RmOptions o;
  o.mode = mode;
  o.sampling = sampling;
  Collect c;
  RmEngine eng(o, c);
  s.run(eng, s.t_lock + 90.0);
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dth = Eigen::Vector3d::Zero();
  double span = 0.0;
  InPlane r;
  for (const Output& x : c.out) {
    if (!x.rm || to_seconds(x.t_ns) < s.t_start + s.t_lock + 40.0) continue;
    dv += x.dv - s.f_body * x.dt;
    dth += x.dth - s.w_body * x.dt;
    span += x.dt;
    ++r.outputs;
  }
  r.acc_mg = dv.head<2>().norm() / span / 9.81e-3;
  r.gyr_dph = dth.head<2>().norm() / span * rad_s_to_deg_h;
  return r;
}

struct Case {
  double hz;
  RmMode mode;
};

class MeanSamples : public ::testing::TestWithParam<Case> {};

TEST_P(MeanSamples, AreDeRotatedAtTheirMidAngle) {
  const Case k = GetParam();
  const InPlane as_point = run_window(k.hz, k.mode, Sampling::point);
  const InPlane as_mean = run_window(k.hz, k.mode, Sampling::mean);
  std::printf("[ measure  ] %g Hz %s: taken as point %.3f mg %.2f °/h, as mean %.4f mg %.3f °/h\n", k.hz,
              k.mode == RmMode::continuous ? "continuous" : "increment", as_point.acc_mg, as_point.gyr_dph,
              as_mean.acc_mg, as_mean.gyr_dph);
  ASSERT_GT(as_mean.outputs, 10u);
  // Taken as point values, the frame turns by Ω·h/2: g·sin(Ω h/2).
  const double expected = 9.81 * std::sin(150.0 * kDeg / k.hz / 2.0) / 9.81e-3;
  EXPECT_NEAR(as_point.acc_mg, expected, 0.15 * expected);
  EXPECT_LT(as_mean.acc_mg, 0.02);
  EXPECT_LT(as_mean.gyr_dph, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Rm, MeanSamples,
                         ::testing::Values(Case{100.0, RmMode::increment}, Case{100.0, RmMode::continuous},
                                           Case{40.0, RmMode::increment}, Case{40.0, RmMode::continuous}));

// Where each kind of sample is kept (the time every angle of it is taken at) and its gain.
TEST(SampleKinds, EachIsKeptWhereItsValuesHold) {
  RmOptions o;  // sampling: mean (the default)
  o.hr_delay_s = 0.0015;
  ASSERT_EQ(o.sampling, Sampling::mean);
  const double rate = 150.0 * kDeg;
  const auto conditioned = [&](SampleKind kind) {
    InputConditioner in(o);
    RmCounters c;
    std::optional<BufferedSample> last;
    for (int k = 0; k < 6; ++k) {
      ImuSample s;
      s.gyr = {0.0, 0.0, rate};
      s.kind = kind;
      last = in.condition(s, 10.0 + 0.01 * k, 0.0, c);
    }
    return *last;
  };
  const BufferedSample mean = conditioned(SampleKind::rates);
  EXPECT_NEAR(mean.t, 10.05 - 0.005, 1e-12);  // the interval's middle
  const double half = 0.5 * rate * 0.01;
  EXPECT_NEAR(mean.inplane_gain, half / std::sin(half), 1e-12);  // the mean's sinc undone
  const BufferedSample inc = conditioned(SampleKind::increments);
  EXPECT_NEAR(inc.t, 10.045, 1e-12);
  EXPECT_EQ(inc.inplane_gain, 1.0);  // already the mid-frame value, whole
  const BufferedSample hr = conditioned(SampleKind::high_rate);
  EXPECT_NEAR(hr.t, 10.05 - 0.0015, 1e-12);  // behind the filter's group delay
  EXPECT_EQ(hr.inplane_gain, 1.0);
  o.sampling = Sampling::point;
  const BufferedSample point = conditioned(SampleKind::rates);
  EXPECT_EQ(point.t, 10.05);
  EXPECT_EQ(point.inplane_gain, 1.0);
  EXPECT_NEAR(conditioned(SampleKind::increments).t, 10.045, 1e-12);  // increments whatever sampling says
  for (const BufferedSample& b : {mean, inc, hr, point}) EXPECT_EQ(b.stamp, 10.05);
}

}  // namespace
}  // namespace rimu::test
