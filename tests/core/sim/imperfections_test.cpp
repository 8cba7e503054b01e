// Issue 19's imperfect triad (core/sim/sensor_triad) and --randomize (core/sim/randomize): each
// term measured against its parameter on noise-free triads and on the simulator's samples in
// both samplings; the draws deterministic, different per seed and within their bounds.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "core/sim/randomize.hpp"
#include "core/sim/rotations.hpp"
#include "core/sim/sensor_triad.hpp"
#include "tests/core/sim/sim_test_support.hpp"

namespace rimu::sim {
namespace {

constexpr double imperf_rate_hz = 100.0;
constexpr double mg_si = 1e-3 * standard_gravity;

TEST(Imperfections, DefaultsAreTheDatasheetsTypicalValuesNotZero) {
  const GyroOptions g;
  const AccOptions a;
  EXPECT_EQ(g.non_orthogonality_mrad, (std::array<double, 3>{0.3, -0.2, 0.25}));
  EXPECT_EQ(g.case_misalignment_mrad, (std::array<double, 3>{0.6, -0.5, 0.4}));
  EXPECT_EQ(g.scale_asymmetry_ppm, (std::array<double, 3>{150.0, -100.0, 80.0}));
  EXPECT_EQ(g.g_sensitivity_dps_per_g[0], 0.001);
  EXPECT_EQ(g.warmup_bias_dps, (std::array<double, 3>{0.01, -0.008, 0.005}));
  EXPECT_EQ(a.non_orthogonality_mrad, (std::array<double, 3>{-0.25, 0.3, -0.15}));
  EXPECT_EQ(a.warmup_bias_mg, (std::array<double, 3>{0.2, -0.15, 0.1}));
  // The triad of before issue 19: its gain is exactly the general matrix.
  const GyroOptions ideal = test::ideal_gyro();
  EXPECT_EQ(gyro_params(ideal).gain, gain_matrix(ideal.scale_error_ppm, ideal.misalignment_mrad));
}

TEST(Imperfections, ScaleAsymmetryGivesTwoScaleFactors) {
  GyroOptions g = test::ideal_gyro();
  g.scale_error_ppm = {500.0, 0.0, -300.0};
  g.scale_asymmetry_ppm = {400.0, -200.0, 1000.0};
  SensorTriad s(gyro_params(g), imperf_rate_hz, Rng(1, RngStream::gyro));
  const double x = 150.0 * deg_to_rad;
  const Eigen::Vector3d plus = s.measure(Eigen::Vector3d::Constant(x)).value / x;
  const Eigen::Vector3d minus = s.measure(Eigen::Vector3d::Constant(-x)).value / -x;
  const double s_[3] = {500e-6, 0.0, -300e-6};
  const double a_[3] = {400e-6, -200e-6, 1000e-6};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(plus[i], (1 + s_[i]) * (1 + a_[i] / 2), 1e-14) << i;
    EXPECT_NEAR(minus[i], (1 + s_[i]) * (1 - a_[i] / 2), 1e-14) << i;
    EXPECT_NEAR(plus[i] - minus[i], (1 + s_[i]) * a_[i], 1e-14) << i;
  }
}

TEST(Imperfections, GSensitivityIsTheMatrixTimesTheSpecificForce) {
  GyroOptions g = test::ideal_gyro();
  g.g_sensitivity_dps_per_g = {0.001, 0.002, -0.003, 0.0, -0.001, 0.0005, 0.004, 0.0, 0.002};
  SensorTriad s(gyro_params(g), imperf_rate_hz, Rng(2, RngStream::gyro));
  const Eigen::Vector3d f(0.5, -1.0, 2.0);  // [g]
  const Eigen::Vector3d e = s.measure(Eigen::Vector3d::Zero(), 0.0, f * standard_gravity).value * rad_to_deg;
  EXPECT_NEAR(e.x(), 0.001 * 0.5 - 0.002 - 0.006, 1e-15);
  EXPECT_NEAR(e.y(), 0.001 + 0.001, 1e-15);
  EXPECT_NEAR(e.z(), 0.002 + 0.004, 1e-15);
  // An accelerometer has none, whatever the force.
  SensorTriad a(acc_params(test::ideal_acc()), imperf_rate_hz, Rng(2, RngStream::acc));
  EXPECT_EQ(a.measure(f * standard_gravity, 0.0, f * standard_gravity).value, f * standard_gravity);
}

TEST(Imperfections, WarmUpDecaysFromItsTurnOnValue) {
  AccOptions a = test::ideal_acc();
  a.turn_on_bias_mg = {1.0, 0.0, 0.0};
  a.warmup_bias_mg = {0.5, -0.3, 0.0};
  a.warmup_tau_s = {60.0, 120.0, 60.0};
  SensorTriad s(acc_params(a), imperf_rate_hz, Rng(3, RngStream::acc));
  const Eigen::Vector3d b0 = s.measure(Eigen::Vector3d::Zero(), 0.0).value / mg_si;
  const Eigen::Vector3d b1 = s.measure(Eigen::Vector3d::Zero(), 120.0).value / mg_si;
  const Eigen::Vector3d b_late = s.measure(Eigen::Vector3d::Zero(), 3600.0).value / mg_si;
  EXPECT_NEAR(b0.x(), 1.5, 1e-12);
  EXPECT_NEAR(b0.y(), -0.3, 1e-12);
  EXPECT_NEAR(b1.x(), 1.0 + 0.5 * std::exp(-2.0), 1e-12);
  EXPECT_NEAR(b1.y(), -0.3 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(b_late.x(), 1.0, 1e-12);
  EXPECT_NEAR(b_late.y(), 0.0, 1e-12);
  EXPECT_EQ(b0.z(), 0.0);
}

TEST(Imperfections, NonOrthogonalityIsLowerTriangular) {
  const Eigen::Matrix3d n = non_orthogonality_matrix({1.0, -2.0, 3.0});
  EXPECT_EQ(n(1, 0), 1e-3);
  EXPECT_EQ(n(2, 0), -2e-3);
  EXPECT_EQ(n(2, 1), 3e-3);
  EXPECT_EQ(n(0, 1), 0.0);
  EXPECT_EQ(n(0, 2), 0.0);
  EXPECT_EQ(n(1, 2), 0.0);
  EXPECT_EQ(n.diagonal(), Eigen::Vector3d::Zero());
  AccOptions a = test::ideal_acc();
  a.non_orthogonality_mrad = {1.0, -2.0, 3.0};
  SensorTriad s(acc_params(a), imperf_rate_hz, Rng(4, RngStream::acc));
  const double g = standard_gravity;
  Eigen::Vector3d m = s.measure(Eigen::Vector3d(g, 0, 0)).value;  // x: y and z see it
  EXPECT_EQ(m.x(), g);
  EXPECT_NEAR(m.y(), 1e-3 * g, 1e-15);
  EXPECT_NEAR(m.z(), -2e-3 * g, 1e-15);
  m = s.measure(Eigen::Vector3d(0, g, 0)).value;  // y: only z sees it
  EXPECT_EQ(m.x(), 0.0);
  EXPECT_NEAR(m.z(), 3e-3 * g, 1e-15);
  m = s.measure(Eigen::Vector3d(0, 0, g)).value;  // z: nobody else
  EXPECT_EQ(m.x(), 0.0);
  EXPECT_EQ(m.y(), 0.0);
}

TEST(Imperfections, CaseMisalignmentIsARotation) {
  const Eigen::Matrix3d r = case_to_triad({1.0, -0.5, 2.0});
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  EXPECT_EQ(case_to_triad({0, 0, 0}), Eigen::Matrix3d::Identity());
  // The triad turned by 1 mrad about x: a force along the case's z shows on the triad's y
  // (x_triad = exp(−[ρ×]) x_case: z − ρ×z = z + ρ_x y).
  AccOptions a = test::ideal_acc();
  a.case_misalignment_mrad = {1.0, 0.0, 0.0};
  SensorTriad s(acc_params(a), imperf_rate_hz, Rng(5, RngStream::acc));
  const Eigen::Vector3d m = s.measure(Eigen::Vector3d(0, 0, standard_gravity)).value;
  EXPECT_NEAR(m.y(), std::sin(1e-3) * standard_gravity, 1e-13);
  EXPECT_NEAR(m.z(), std::cos(1e-3) * standard_gravity, 1e-13);
  EXPECT_NEAR(m.norm(), standard_gravity, 1e-13);  // a rotation: no scale
}

/// A locked platform (never turns) standing level: the sensor sees (0, 0, g) and the Earth rate.
SimOptions locked_standing(Sampling sampling) {
  SimOptions o = test::quiet_options(20.0);
  o.platform.locked_s = 100.0;
  o.sensor.sampling = sampling;
  o.vehicle.gravity_mps2 = standard_gravity;  // exactly 1 g (the default: normal gravity, 1.00045 g here)
  return o;
}

TEST(Imperfections, SimulatorAppliesGSensitivityAndWarmUpInBothSamplings) {
  for (const Sampling sampling : {Sampling::point, Sampling::mean}) {
    SimOptions o = locked_standing(sampling);
    o.sensor.gyro.g_sensitivity_dps_per_g = {0, 0, 0.002, 0, 0, 0, 0, 0, -0.001};
    o.sensor.acc.warmup_bias_mg = {0.0, 0.0, 1.0};
    o.sensor.acc.warmup_tau_s = {5.0, 5.0, 5.0};
    const test::Run r = test::run(o);
    const SimSample& first = r.samples.front();
    const SimSample& last = r.samples.back();  // t = 19.99 s
    EXPECT_NEAR(first.gyr.x() * rad_to_deg, 0.002, 1e-9) << to_string(sampling);
    EXPECT_NEAR(first.gyr.z() * rad_to_deg, -0.001, 1e-9) << to_string(sampling);
    // Mean sampling: sample 0 is the internal interval (−h, 0], its middle clamped to 0.
    EXPECT_NEAR((first.acc.z() - standard_gravity) / mg_si, 1.0, 1e-6) << to_string(sampling);
    // The mean over (t − dt, t] of exp(−τ/5) is exp(−t/5)·(e^{dt/5} − 1)·5/dt ≈ exp(−(t − dt/2)/5).
    const double t_eff = sampling == Sampling::mean ? last.t_sim - 0.005 : last.t_sim;
    EXPECT_NEAR((last.acc.z() - standard_gravity) / mg_si, std::exp(-t_eff / 5.0), 1e-6) << to_string(sampling);
  }
}

TEST(Imperfections, MeanSamplingAppliesTheAsymmetryAtTheInternalRate) {
  // The platform turns at a constant rate: every internal sample and the point sample see the
  // same axial input, so the mean equals the point value (the error acts per internal sample).
  for (const double rate : {150.0, -150.0}) {
    SimOptions o = test::quiet_options(6.0);
    o.platform.rate_dps = rate;
    o.sensor.gyro.scale_asymmetry_ppm = {0.0, 0.0, 2000.0};
    SimOptions m = o;
    m.sensor.sampling = Sampling::mean;
    const test::Run p = test::run(o);
    const test::Run q = test::run(m);
    const double k = 1.0 + (rate > 0 ? 1.0 : -1.0) * 1000e-6;
    const SimSample& sp = p.samples.back();
    const SimSample& sq = q.samples.back();
    EXPECT_NEAR(sp.gyr.z() / (rate * deg_to_rad), k, 1e-12);
    EXPECT_NEAR(sq.gyr.z() / (rate * deg_to_rad), k, 1e-9);
  }
}

/// Every randomized number of an options set, in a fixed order.
std::vector<double> drawn_values(const SimOptions& o) {
  std::vector<double> v;
  auto add = [&v](const auto& a) { v.insert(v.end(), a.begin(), a.end()); };
  const GyroOptions& g = o.sensor.gyro;
  const AccOptions& a = o.sensor.acc;
  add(g.turn_on_bias_dps), add(g.bias_instability_dph), add(g.bias_corr_time_s), add(g.noise_density_dps_rthz);
  add(g.scale_error_ppm), add(g.non_orthogonality_mrad), add(g.case_misalignment_mrad), add(g.scale_asymmetry_ppm);
  add(g.g_sensitivity_dps_per_g), add(g.warmup_bias_dps), add(g.warmup_tau_s);
  add(a.turn_on_bias_mg), add(a.bias_instability_mg), add(a.bias_corr_time_s), add(a.noise_density_ug_rthz);
  add(a.scale_error_ppm), add(a.non_orthogonality_mrad), add(a.case_misalignment_mrad), add(a.scale_asymmetry_ppm);
  add(a.warmup_bias_mg), add(a.warmup_tau_s);
  v.push_back(o.platform.mount_tilt_deg);
  v.push_back(o.platform.mount_tilt_azimuth_deg);
  add(o.platform.lever_arm_m);
  for (const RippleHarmonic& h : o.platform.ripple) v.push_back(h.amplitude), v.push_back(h.phase_deg);
  add(o.reed.angle_error_deg);
  v.push_back(o.reed.half_width_deg);
  return v;
}

TEST(Imperfections, RandomizeIsDeterministicPerSeed) {
  const SimOptions base;
  const SimOptions a = randomize_imperfections(base, 7);
  const SimOptions b = randomize_imperfections(base, 7);
  const SimOptions c = randomize_imperfections(base, 8);
  EXPECT_EQ(drawn_values(a), drawn_values(b));
  const std::vector<double> va = drawn_values(a), vc = drawn_values(c);
  ASSERT_EQ(va.size(), vc.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < va.size(); ++i) same += va[i] == vc[i];
  EXPECT_EQ(same, 1u);  // only the index magnet's error (0 by definition)
  // What is not an imperfection is kept; the general misalignment is replaced by the geometry.
  EXPECT_EQ(a.seed, base.seed);
  EXPECT_EQ(a.duration_s, base.duration_s);
  EXPECT_EQ(a.platform.rate_dps, base.platform.rate_dps);
  EXPECT_EQ(a.sensor.gyro.misalignment_mrad, (std::array<double, 6>{}));
  EXPECT_EQ(a.reed.angle_error_deg.size(), 4u);
  EXPECT_EQ(a.platform.ripple.size(), 3u);
}

TEST(Imperfections, RandomizedValuesStayWithinTheirBounds) {
  const RandomizeBounds b;
  SimOptions base;
  double sum2_nonorth = 0.0, sum2_warm = 0.0;
  int n_nonorth = 0;
  double tilt_max = 0.0;
  constexpr int draws = 1000;
  for (int seed = 0; seed < draws; ++seed) {
    base.reed.magnets = seed % 3 == 0 ? 16 : 4;
    const SimOptions o = randomize_imperfections(base, static_cast<std::uint64_t>(seed));
    ASSERT_TRUE(validate(o).has_value()) << "seed " << seed << ": " << validate(o).error().text();
    const GyroOptions& g = o.sensor.gyro;
    const AccOptions& a = o.sensor.acc;
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      EXPECT_LE(std::abs(g.turn_on_bias_dps[k]), 3 * b.gyro_turn_on_sigma_dps);
      EXPECT_LE(std::abs(a.turn_on_bias_mg[k]), 3 * b.acc_turn_on_sigma_mg);
      EXPECT_GE(g.bias_instability_dph[k], b.gyro_bias_instability_lo_dph);
      EXPECT_LE(g.bias_instability_dph[k], b.gyro_bias_instability_hi_dph);
      EXPECT_GE(a.noise_density_ug_rthz[k], 120.0 * b.acc_noise_lo);
      EXPECT_LE(a.noise_density_ug_rthz[k], 120.0 * b.acc_noise_hi);
      EXPECT_LE(std::abs(g.non_orthogonality_mrad[k]), 0.05 * deg_to_rad * 1e3);  // the datasheet's 0.05°
      EXPECT_LE(std::abs(a.case_misalignment_mrad[k]), 0.1 * deg_to_rad * 1e3);   // 0.1°
      EXPECT_LE(std::abs(g.scale_asymmetry_ppm[k]), 3 * b.gyro_asymmetry_sigma_ppm);
      EXPECT_LE(std::abs(g.warmup_bias_dps[k]), 3 * b.gyro_warmup_sigma_dps);
      EXPECT_GE(g.warmup_tau_s[k], b.warmup_tau_lo_s);
      EXPECT_LE(a.warmup_tau_s[k], b.warmup_tau_hi_s);
      EXPECT_LE(std::abs(o.platform.lever_arm_m[k]), b.lever_arm_hi_m);
      sum2_nonorth += g.non_orthogonality_mrad[k] * g.non_orthogonality_mrad[k];
      sum2_warm += a.warmup_bias_mg[k] * a.warmup_bias_mg[k];
      ++n_nonorth;
    }
    for (double x : g.g_sensitivity_dps_per_g) EXPECT_LE(std::abs(x), 3 * b.gyro_g_sensitivity_sigma_dps_per_g);
    EXPECT_GE(o.platform.mount_tilt_deg, 0.0);
    EXPECT_LE(o.platform.mount_tilt_deg, b.mount_tilt_hi_deg);
    tilt_max = std::max(tilt_max, o.platform.mount_tilt_deg);
    for (double e : o.reed.angle_error_deg) EXPECT_LE(std::abs(e), b.magnet_error_hi_deg);
    EXPECT_EQ(o.reed.angle_error_deg[0], 0.0);  // the index magnet defines the body frame
    EXPECT_LE(o.reed.half_width_deg, b.half_width_hi_deg);
    EXPECT_EQ(o.platform.ripple[0].harmonic, 1);
    EXPECT_LE(o.platform.ripple[0].amplitude, b.ripple1_hi);
  }
  // The spread is the documented one (3σ = the datasheet maximum), not a degenerate draw.
  EXPECT_NEAR(std::sqrt(sum2_nonorth / n_nonorth), b.non_orthogonality_sigma_mrad, 0.1 * b.non_orthogonality_sigma_mrad);
  EXPECT_NEAR(std::sqrt(sum2_warm / n_nonorth), b.acc_warmup_sigma_mg, 0.1 * b.acc_warmup_sigma_mg);
  EXPECT_GT(tilt_max, 0.9 * b.mount_tilt_hi_deg);
}

}  // namespace
}  // namespace rimu::sim
