// Bias instability: the Gauss–Markov process, its Allan deviation, and its sizing from B.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/sim/allan_deviation.hpp"
#include "core/sim/gauss_markov.hpp"

namespace rimu::sim {
namespace {

TEST(GaussMarkov, AllanDeviationFormulaPeaksWhereTheHeaderSays) {
  // Scan x = τ/τc for the maximum of the closed form.
  double best = 0, best_x = 0;
  for (double x = 0.5; x < 5.0; x += 1e-4) {
    const double a = gm_allan_deviation(1.0, 1.0, x);
    if (a > best) {
      best = a;
      best_x = x;
    }
  }
  EXPECT_NEAR(best, gm_adev_peak_ratio, 1e-6);
  EXPECT_NEAR(best_x, gm_adev_peak_tau_ratio, 2e-3);
  // Limits: √(2x/3) for small x, √(2/x) for large x; the series joins the closed form.
  EXPECT_NEAR(gm_allan_deviation(1.0, 1.0, 1e-3), std::sqrt(2e-3 / 3.0 * (1 - 0.75e-3)), 1e-8);
  EXPECT_NEAR(gm_allan_deviation(1.0, 1.0, 1e-5), std::sqrt(2e-5 / 3.0), 1e-8);
  // Series (below 1e-4) and closed form (above, rounding-limited there) meet.
  EXPECT_NEAR(gm_allan_deviation(1.0, 1.0, 0.9999999e-4), gm_allan_deviation(1.0, 1.0, 1.0000001e-4), 2e-6);
  EXPECT_NEAR(gm_allan_deviation(1.0, 1.0, 1e4), std::sqrt(2.0 / 1e4), 1e-4);
}

TEST(GaussMarkov, SizingFromBiasInstability) {
  const double b = 10.0;
  const double sigma = gm_sigma_for_bias_instability(b);
  EXPECT_NEAR(gm_allan_deviation(sigma, 30.0, gm_adev_peak_tau_ratio * 30.0), b, 1e-4 * b);
}

TEST(GaussMarkov, StationaryStandardDeviationIsSigma) {
  const double sigma = 2.5, tau = 1.0, dt = 0.1;
  GaussMarkov gm(sigma, tau, dt);
  Rng rng(11, RngStream::gyro);
  gm.start(rng);
  constexpr int n = 400000;  // 40 000 correlation times
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = gm.step(rng);
    s += v;
    s2 += v * v;
  }
  const double mean = s / n;
  const double sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd, sigma, 0.10 * sigma);
  EXPECT_NEAR(sd, sigma, 0.02 * sigma);  // what this length really achieves
  EXPECT_NEAR(mean, 0.0, 0.05 * sigma);
}

TEST(GaussMarkov, CorrelationAtOneTauIsOneOverE) {
  const double tau = 2.0, dt = 0.1;
  GaussMarkov gm(1.0, tau, dt);
  Rng rng(3, RngStream::acc);
  gm.start(rng);
  std::vector<double> v(300000);
  for (double& x : v) x = gm.step(rng);
  const std::size_t lag = static_cast<std::size_t>(tau / dt);
  double c0 = 0, c1 = 0;
  for (std::size_t i = 0; i + lag < v.size(); ++i) {
    c0 += v[i] * v[i];
    c1 += v[i] * v[i + lag];
  }
  EXPECT_NEAR(c1 / c0, std::exp(-1.0), 0.03);
}

TEST(GaussMarkov, SimulatedAllanDeviationFloorMatchesBiasInstability) {
  // B = 10 (any unit), τc = 30 s, sampled at 1 Hz for 2000 τc.
  const double b = 10.0, tau_c = 30.0, dt = 1.0;
  GaussMarkov gm(gm_sigma_for_bias_instability(b), tau_c, dt);
  Rng rng(5, RngStream::gyro);
  gm.start(rng);
  std::vector<double> y(60000);
  for (double& x : y) x = gm.step(rng);
  // The floor the process produces: its largest ADEV over a log grid around the peak.
  double floor = 0;
  for (double m = 10; m <= 200; m *= 1.15) {
    floor = std::max(floor, allan_deviation(y, dt, static_cast<std::size_t>(m)));
  }
  EXPECT_NEAR(floor, b, 0.15 * b);
  const auto m_peak = static_cast<std::size_t>(gm_adev_peak_tau_ratio * tau_c / dt);
  EXPECT_NEAR(allan_deviation(y, dt, m_peak), b, 0.15 * b);
}

TEST(GaussMarkov, ZeroSigmaIsOff) {
  GaussMarkov gm(0.0, 10.0, 0.01);
  Rng rng(1, RngStream::gyro);
  gm.start(rng);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(gm.step(rng), 0.0);
}

TEST(AllanDeviation, WhiteNoiseFallsAsOneOverRootTau) {
  Rng rng(9, RngStream::acc);
  const double dt = 0.01, n_density = 0.5;
  std::vector<double> y(200000);
  for (double& x : y) x = n_density / std::sqrt(dt) * rng.normal();
  EXPECT_NEAR(allan_deviation(y, dt, 100), n_density, 0.05 * n_density);       // τ = 1 s
  EXPECT_NEAR(allan_deviation(y, dt, 1000), n_density / std::sqrt(10.0), 0.1 * n_density / std::sqrt(10.0));
  EXPECT_EQ(allan_deviation(std::vector<double>(10, 1.0), dt, 5), 0.0);  // too short
}

}  // namespace
}  // namespace rimu::sim
