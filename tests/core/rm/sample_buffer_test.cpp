// SampleBuffer: the cumulative angle between samples and its inverse.
#include "core/rm/sample_buffer.hpp"

#include <gtest/gtest.h>

namespace rimu {
namespace {

// Samples of a linearly rising (or falling) rate, with the trapezoidal angle, as the
// engine keeps them: the angle is exactly quadratic in time then.
SampleBuffer ramp(double sign) {
  SampleBuffer b(64);
  double angle = 0.0, prev_rate = 0.0;
  for (int i = 0; i < 40; ++i) {
    BufferedSample s;
    s.t = 0.01 * i;
    s.rate = sign * (0.5 + 3.0 * s.t);
    if (i > 0) angle += 0.5 * (prev_rate + s.rate) * 0.01;
    s.angle = angle;
    prev_rate = s.rate;
    b.push(s);
  }
  return b;
}

TEST(SampleBuffer, AngleIsQuadraticBetweenSamplesOfALinearRate) {
  const SampleBuffer b = ramp(1.0);
  for (double t : {0.003, 0.0137, 0.2051, 0.389}) EXPECT_NEAR(b.angle_at(t), 0.5 * t + 1.5 * t * t, 1e-15) << t;
}

TEST(SampleBuffer, TimeAtAngleInvertsTheAngleEitherWay) {
  for (double sign : {1.0, -1.0}) {
    const SampleBuffer b = ramp(sign);
    for (double t : {0.0042, 0.0137, 0.1, 0.2051, 0.3777}) {
      const double a = sign * (0.5 * t + 1.5 * t * t);
      EXPECT_NEAR(b.time_at_angle(a, 0.0, 0.39), t, 1e-12) << "sign " << sign << " t " << t;
      EXPECT_NEAR(b.time_at_angle(a, t - 0.05 > 0 ? t - 0.05 : 0.0, t + 0.003), t, 1e-12);
    }
    // Outside the angles of [t_lo, t_hi]: the nearer end.
    EXPECT_EQ(b.time_at_angle(sign * 10.0, 0.1, 0.2), 0.2);
    EXPECT_EQ(b.time_at_angle(-sign * 1.0, 0.1, 0.2), 0.1);
  }
}

}  // namespace
}  // namespace rimu
