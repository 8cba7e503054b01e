// The sensor error model: each error term's mean against its parameter, the white noise's
// Allan deviation against the noise density, clipping.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/sim/allan_deviation.hpp"
#include "core/sim/rotations.hpp"
#include "core/sim/sensor_triad.hpp"
#include "tests/core/sim/sim_test_support.hpp"

namespace rimu::sim {
namespace {

constexpr double rate_hz = 100.0;

/// Mean of the error (output − input) over n samples of a constant input.
Eigen::Vector3d mean_error(SensorTriad& s, const Eigen::Vector3d& input, int n) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) sum += s.measure(input).value - input;
  return sum / n;
}

TEST(SensorTriad, TurnOnBiasIsTheMeanError) {
  GyroOptions g = test::ideal_gyro();
  g.turn_on_bias_dps = {0.055, -0.177, 0.019};
  g.noise_density_dps_rthz = {0.007, 0.007, 0.007};
  SensorTriad s(gyro_params(g), rate_hz, Rng(1, RngStream::gyro));
  constexpr int n = 40000;
  const Eigen::Vector3d e = mean_error(s, Eigen::Vector3d::Zero(), n) * rad_to_deg;
  const double tol = 5.0 * 0.007 * std::sqrt(rate_hz) / std::sqrt(n);  // 5 σ of the mean
  EXPECT_NEAR(e.x(), 0.055, tol);
  EXPECT_NEAR(e.y(), -0.177, tol);
  EXPECT_NEAR(e.z(), 0.019, tol);

  AccOptions a = test::ideal_acc();
  a.turn_on_bias_mg = {-1.5, 2.0, -2.4};
  a.noise_density_ug_rthz = {120, 120, 120};
  SensorTriad acc(acc_params(a), rate_hz, Rng(1, RngStream::acc));
  const Eigen::Vector3d ea = mean_error(acc, Eigen::Vector3d(0, 0, 9.8), n) / (1e-3 * standard_gravity);
  const double tol_mg = 5.0 * 0.120 * std::sqrt(rate_hz) / std::sqrt(n);
  EXPECT_NEAR(ea.x(), -1.5, tol_mg);
  EXPECT_NEAR(ea.y(), 2.0, tol_mg);
  EXPECT_NEAR(ea.z(), -2.4, tol_mg);
}

TEST(SensorTriad, ScaleErrorIsProportionalToTheInput) {
  GyroOptions g = test::ideal_gyro();
  g.scale_error_ppm = {1000, -500, 2000};
  g.noise_density_dps_rthz = {0.007, 0.007, 0.007};
  SensorTriad s(gyro_params(g), rate_hz, Rng(2, RngStream::gyro));
  const Eigen::Vector3d input = Eigen::Vector3d(150, -100, 200) * deg_to_rad;
  constexpr int n = 20000;
  const Eigen::Vector3d e = mean_error(s, input, n);
  const double tol = 5.0 * 0.007 * deg_to_rad * std::sqrt(rate_hz) / std::sqrt(n);
  EXPECT_NEAR(e.x(), 1000e-6 * input.x(), tol);
  EXPECT_NEAR(e.y(), -500e-6 * input.y(), tol);
  EXPECT_NEAR(e.z(), 2000e-6 * input.z(), tol);
}

TEST(SensorTriad, MisalignmentCouplesTheOtherAxes) {
  AccOptions a = test::ideal_acc();
  // xy, xz, yx, yz, zx, zy [mrad]
  a.misalignment_mrad = {1.0, -2.0, 3.0, 0.5, -1.5, 2.5};
  a.noise_density_ug_rthz = {120, 120, 120};
  SensorTriad s(acc_params(a), rate_hz, Rng(3, RngStream::acc));
  constexpr int n = 20000;
  const double tol = 5.0 * 120e-6 * standard_gravity * std::sqrt(rate_hz) / std::sqrt(n);
  const double g = 9.8;
  // Input along x: y and z pick up m_yx and m_zx.
  Eigen::Vector3d e = mean_error(s, Eigen::Vector3d(g, 0, 0), n);
  EXPECT_NEAR(e.x(), 0.0, tol);
  EXPECT_NEAR(e.y(), 3.0e-3 * g, tol);
  EXPECT_NEAR(e.z(), -1.5e-3 * g, tol);
  // Input along y: m_xy and m_zy.
  e = mean_error(s, Eigen::Vector3d(0, g, 0), n);
  EXPECT_NEAR(e.x(), 1.0e-3 * g, tol);
  EXPECT_NEAR(e.z(), 2.5e-3 * g, tol);
  // Input along z: m_xz and m_yz.
  e = mean_error(s, Eigen::Vector3d(0, 0, g), n);
  EXPECT_NEAR(e.x(), -2.0e-3 * g, tol);
  EXPECT_NEAR(e.y(), 0.5e-3 * g, tol);
  // The matrix itself.
  const Eigen::Matrix3d m = gain_matrix({10, 20, 30}, {1, 2, 3, 4, 5, 6});
  EXPECT_DOUBLE_EQ(m(0, 0), 1.0 + 10e-6);
  EXPECT_DOUBLE_EQ(m(0, 1), 1e-3);
  EXPECT_DOUBLE_EQ(m(0, 2), 2e-3);
  EXPECT_DOUBLE_EQ(m(1, 0), 3e-3);
  EXPECT_DOUBLE_EQ(m(1, 2), 4e-3);
  EXPECT_DOUBLE_EQ(m(2, 0), 5e-3);
  EXPECT_DOUBLE_EQ(m(2, 1), 6e-3);
}

/// Allan deviation at τ = 1 s of each axis of a triad at rest, with every default error on.
template <class Options>
Eigen::Vector3d adev_1s(const Options& o, TriadParams (*params)(const Options&), RngStream stream, double rate) {
  SensorTriad s(params(o), rate, Rng(4, stream));
  const auto n = static_cast<std::size_t>(1000.0 * rate);  // 1000 s
  std::vector<std::vector<double>> y(3, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = s.measure(Eigen::Vector3d::Zero()).value;
    for (int a = 0; a < 3; ++a) y[static_cast<std::size_t>(a)][i] = v[a];
  }
  Eigen::Vector3d r;
  for (int a = 0; a < 3; ++a) {
    r[a] = allan_deviation(y[static_cast<std::size_t>(a)], 1.0 / rate, static_cast<std::size_t>(rate));
  }
  return r;
}

TEST(SensorTriad, AllanDeviationAtOneSecondIsTheNoiseDensity) {
  const Eigen::Vector3d g = adev_1s(GyroOptions{}, &gyro_params, RngStream::gyro, 100.0) * rad_to_deg;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g[a], 0.007, 0.1 * 0.007) << "gyro axis " << a;
  const Eigen::Vector3d acc = adev_1s(AccOptions{}, &acc_params, RngStream::acc, 100.0) / (1e-6 * standard_gravity);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(acc[a], 120.0, 0.1 * 120.0) << "acc axis " << a;
  // The paper's 40 Hz: same density, so the same Allan deviation.
  const Eigen::Vector3d g40 = adev_1s(GyroOptions{}, &gyro_params, RngStream::gyro, 40.0) * rad_to_deg;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g40[a], 0.007, 0.1 * 0.007) << "gyro axis " << a << " at 40 Hz";
}

TEST(SensorTriad, WhiteNoisePerSampleIsDensityTimesRootRate) {
  GyroOptions g = test::ideal_gyro();
  g.noise_density_dps_rthz = {0.007, 0.014, 0.0};
  SensorTriad s(gyro_params(g), 40.0, Rng(5, RngStream::gyro));
  constexpr int n = 40000;
  Eigen::Vector3d s2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const SensorTriad::Reading r = s.measure(Eigen::Vector3d::Zero());
    EXPECT_EQ(r.value, r.white);  // nothing but the noise
    s2 += r.white.cwiseProduct(r.white);
  }
  const Eigen::Vector3d sd = (s2 / n).cwiseSqrt() * rad_to_deg;
  EXPECT_NEAR(sd.x(), 0.007 * std::sqrt(40.0), 0.02 * 0.007 * std::sqrt(40.0));
  EXPECT_NEAR(sd.y(), 0.014 * std::sqrt(40.0), 0.02 * 0.014 * std::sqrt(40.0));
  EXPECT_EQ(sd.z(), 0.0);
}

TEST(SensorTriad, ClippingAtTheRangeSetsTheAxisFlags) {
  SensorTriad gyro(gyro_params(test::ideal_gyro()), rate_hz, Rng(6, RngStream::gyro));
  const double range = 2000.0 * deg_to_rad;
  const SensorTriad::Reading r = gyro.measure(Eigen::Vector3d(0.0, -2100.0, 2500.0) * deg_to_rad);
  EXPECT_FALSE(r.clipped[0]);
  EXPECT_TRUE(r.clipped[1]);
  EXPECT_TRUE(r.clipped[2]);
  EXPECT_DOUBLE_EQ(r.value.y(), -range);
  EXPECT_DOUBLE_EQ(r.value.z(), range);
  EXPECT_FALSE(gyro.measure(Eigen::Vector3d(0, 0, 1999.0 * deg_to_rad)).clipped[2]);

  SensorTriad acc(acc_params(test::ideal_acc()), rate_hz, Rng(6, RngStream::acc));
  const SensorTriad::Reading ra = acc.measure(Eigen::Vector3d(17.0, 0, 0) * standard_gravity);
  EXPECT_TRUE(ra.clipped[0]);
  EXPECT_DOUBLE_EQ(ra.value.x(), 16.0 * standard_gravity);
}

TEST(SensorTriad, BiasInstabilityWandersWithTheConfiguredSigma) {
  GyroOptions g = test::ideal_gyro();
  g.bias_instability_dph = {10, 10, 10};
  g.bias_corr_time_s = {1, 1, 1};
  const TriadParams p = gyro_params(g);
  const double sigma = 10.0 / gm_adev_peak_ratio * deg_to_rad / 3600.0;
  EXPECT_NEAR(p.gm_sigma.x(), sigma, 1e-12);
  SensorTriad s(p, 10.0, Rng(7, RngStream::gyro));
  constexpr int n = 100000;  // 10 000 τc
  Eigen::Vector3d s2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = s.measure(Eigen::Vector3d::Zero()).value;
    s2 += v.cwiseProduct(v);
  }
  const Eigen::Vector3d sd = (s2 / n).cwiseSqrt();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(sd[a], sigma, 0.1 * sigma);
}

}  // namespace
}  // namespace rimu::sim
