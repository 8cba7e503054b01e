#include "core/eval/error_growth.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"

namespace rimu::eval {
namespace {

TEST(ErrorGrowth, MatchesEquation3) {
  const Eigen::Vector3d dw(1e-3, -2e-3, 0.0);
  const Eigen::Vector3d da(0.01, 0.0, -0.02);
  const double T = 300.0;
  const ErrorGrowth e = error_growth(dw, da, T);
  EXPECT_DOUBLE_EQ(e.eps.x(), 0.3);
  EXPECT_DOUBLE_EQ(e.eps.y(), -0.6);
  EXPECT_DOUBLE_EQ(e.dv.x(), 0.01 * 300 + 1e-3 * 9.81 * 300 * 300 / 2);
  EXPECT_DOUBLE_EQ(e.dv.z(), -0.02 * 300);
  EXPECT_DOUBLE_EQ(e.ds.y(), -2e-3 * 9.81 * 300.0 * 300.0 * 300.0 / 6);
}

TEST(ErrorGrowth, PaperStaticColumnIsConsistent) {
  // Table 2, static X: ε = 16.35° gives ΔV ≈ 415 m/s when Δω dominates.
  const double dw = 16.35 * deg_to_rad / 300.0;
  const ErrorGrowth e = error_growth(Eigen::Vector3d(dw, 0, 0), Eigen::Vector3d::Zero(), 300.0);
  EXPECT_NEAR(e.dv.x(), 415.37, 6.0);
  EXPECT_NEAR(e.ds.x() / 1000.0, 41.46, 0.6);
}

TEST(NoiseFloor, MtiGyroFloorAt300s) {
  const double ng = 0.007 * deg_to_rad;  // 0.007 °/s/√Hz
  const NoiseFloor f = noise_floor(ng, 120e-6 * standard_gravity, 300.0);
  EXPECT_NEAR(f.eps * rad_to_deg, 0.1212, 0.0005);
  EXPECT_GT(f.dv, f.eps * 9.81 * 150.0);
}

TEST(CumulativeIntegral, TrapezoidAndInterpolation) {
  CumulativeIntegral c;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    c.add(t, Eigen::Vector3d(1.0, t, -2.0));
  }
  EXPECT_NEAR(c.integral(0.0, 1.0).x(), 1.0, 1e-12);
  EXPECT_NEAR(c.integral(0.0, 1.0).y(), 0.5, 1e-12);  // exact for a linear signal
  EXPECT_NEAR(c.integral(0.255, 0.755).x(), 0.5, 1e-12);
  EXPECT_NEAR(c.integral(0.25, 0.75).z(), -1.0, 1e-12);
  // Outside the grid the end values hold.
  EXPECT_NEAR(c.integral(-5.0, 0.0).x(), 0.0, 1e-15);
  EXPECT_NEAR(c.integral(1.0, 9.0).x(), 0.0, 1e-15);
}

TEST(CumulativeIntegral, IgnoresOutOfOrderSamples) {
  CumulativeIntegral c;
  c.add(0.0, Eigen::Vector3d::Ones());
  c.add(1.0, Eigen::Vector3d::Ones());
  c.add(0.5, Eigen::Vector3d::Constant(100.0));
  c.add(2.0, Eigen::Vector3d::Ones());
  EXPECT_NEAR(c.integral(0.0, 2.0).x(), 2.0, 1e-12);
}

TEST(CumulativeIntegral, PreIntegratedSamples) {
  CumulativeIntegral c;
  c.add_integrated(0.0, Eigen::Vector3d(0, 0, 0));
  c.add_integrated(1.0, Eigen::Vector3d(2, 0, 0));
  EXPECT_NEAR(c.integral(0.25, 0.75).x(), 1.0, 1e-12);
}

}  // namespace
}  // namespace rimu::eval
