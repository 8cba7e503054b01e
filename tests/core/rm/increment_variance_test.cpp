// IncrementVariance: the white-noise share of an interval, the error of a windowed bias
// estimate under the simulator's Gauss–Markov bias (checked against the simulator's own
// process, seeded), the platform turn's share and the priors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/rm/increment_variance.hpp"
#include "core/rm/mode_error.hpp"
#include "core/sim/gauss_markov.hpp"
#include "core/sim/rng.hpp"

namespace rimu {
namespace {

constexpr double N_g = 1.2217305e-4;  // MTi-1: 0.007 °/s/√Hz
constexpr double N_a = 1.1767980e-3;  // 120 µg/√Hz

TriadErrorModel white_only(double n) { return TriadErrorModel{n, 0.0, 30.0, 0.0}; }

// An output of dt (its end time t is apply()'s argument).
Output interval(double dt) {
  Output o;
  o.dt = dt;
  return o;
}

TEST(IncrementVariance, WhiteNoiseOverAnIntervalIsNSquaredDt) {
  const IncrementVariance v(white_only(N_g), white_only(N_a));
  Output o = interval(0.6);
  v.apply(o, 100.0, IncrementExposure{0.6, 0.0}, BiasReference{true, 1e9, 100.0}, BiasReference{true, 1e9, 100.0});
  ASSERT_TRUE(o.has_var);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(o.dth_var[k], N_g * N_g * 0.6, 1e-6 * N_g * N_g * 0.6) << k;
    EXPECT_NEAR(o.dv_var[k], N_a * N_a * 0.6, 1e-6 * N_a * N_a * 0.6) << k;
  }
  EXPECT_NEAR(o.dth_var.z(), N_g * N_g * 0.6, 1e-6 * N_g * N_g * 0.6);
  EXPECT_DOUBLE_EQ(o.dv_var.z(), N_a * N_a * 0.6) << "the axial accelerometer's prior is 0 here";
}

TEST(IncrementVariance, AMeanOverAWindowErrsByNSquaredOverT) {
  const TriadErrorModel m = white_only(N_g);
  EXPECT_DOUBLE_EQ(IncrementVariance::bias_error_var(m, BiasReference{true, 40.0, 10.0}, 500.0), N_g * N_g / 40.0);
  const TriadErrorModel with_prior{N_g, 0.0, 30.0, 1e-3};
  EXPECT_DOUBLE_EQ(IncrementVariance::bias_error_var(with_prior, BiasReference{}, 5.0), 1e-6) << "no estimate: the prior";
  EXPECT_DOUBLE_EQ(IncrementVariance::bias_error_var(with_prior, BiasReference{true, 0.0, 5.0}, 5.0), 1e-6)
      << "an empty window is no estimate";
  EXPECT_DOUBLE_EQ(IncrementVariance::bias_error_var(m, BiasReference{true, 40.0, 10.0, 3e-9}, 500.0),
                   N_g * N_g / 40.0 + 3e-9)
      << "what the estimate absorbed adds";
}

TEST(IncrementVariance, TheDriftSinceTheWindowIsTheSimulatorsProcess) {
  // B = 10 °/h, τc = 30 s: the estimate is the process's mean over a 20 s window; at the
  // window's end, 10 s and 90 s after it, b(t) − mean from 8000 seeded realisations.
  const TriadErrorModel m{0.0, 4.8481368e-5, 30.0, 0.0};
  const double sigma = m.gm_sigma();
  EXPECT_NEAR(sigma, sim::gm_sigma_for_bias_instability(4.8481368e-5), 1e-12);
  const double h = 0.1, T = 20.0;
  const std::vector<double> ages = {0.0, 10.0, 90.0};
  std::vector<double> sum2(ages.size(), 0.0);
  sim::Rng rng(7, sim::RngStream::gyro);
  const int trials = 8000;
  for (int n = 0; n < trials; ++n) {
    sim::GaussMarkov gm(sigma, 30.0, h);
    gm.start(rng);
    double mean = 0.0;
    const int in_window = static_cast<int>(T / h);
    // Trapezoid mean over [0, T].
    double prev = gm.value();
    for (int i = 0; i < in_window; ++i) {
      const double next = gm.step(rng);
      mean += 0.5 * (prev + next) * h / T;
      prev = next;
    }
    double t = T;
    for (std::size_t k = 0; k < ages.size(); ++k) {
      while (t < T + ages[k] - 1e-9) {
        gm.step(rng);
        t += h;
      }
      const double e = gm.value() - mean;
      sum2[k] += e * e;
    }
  }
  for (std::size_t k = 0; k < ages.size(); ++k) {
    const double model = IncrementVariance::bias_error_var(m, BiasReference{true, T, T}, T + ages[k]);
    const double measured = sum2[k] / trials;
    EXPECT_NEAR(measured / model, 1.0, 0.05) << "age " << ages[k] << " s: model " << model << ", measured " << measured;
  }
  // Long after the window the estimate and b(t) are independent: σ²(1 + V(T/τc)).
  const double x = T / 30.0;
  const double far = sigma * sigma * (1.0 + 2.0 * (x - 1.0 + std::exp(-x)) / (x * x));
  EXPECT_NEAR(IncrementVariance::bias_error_var(m, BiasReference{true, T, T}, 1e6), far, 1e-9 * far);
  // Inside the window the error is smaller than at its end.
  EXPECT_LT(IncrementVariance::bias_error_var(m, BiasReference{true, T, T}, 0.5 * T),
            IncrementVariance::bias_error_var(m, BiasReference{true, T, T}, T));
}

TEST(IncrementVariance, APlatformTurnAveragesTheInPlaneBiasError) {
  EXPECT_DOUBLE_EQ(IncrementVariance::turn_factor(0.0), 1.0);
  EXPECT_NEAR(IncrementVariance::turn_factor(std::numbers::pi / 2), 8.0 / (std::numbers::pi * std::numbers::pi), 1e-12);
  EXPECT_NEAR(IncrementVariance::turn_factor(2.0 * std::numbers::pi), 0.0, 1e-15) << "a whole turn cancels it";
  EXPECT_DOUBLE_EQ(IncrementVariance::turn_factor(-1.0), IncrementVariance::turn_factor(1.0));
  EXPECT_NEAR(IncrementVariance::turn_factor(1e-5), 1.0, 1e-10);

  // Only the estimated in-plane axes turn with S; the axial gyro does not.
  const TriadErrorModel a{0.0, 0.0, 80.0, 2e-2};
  const IncrementVariance v(TriadErrorModel{N_g, 0.0, 30.0, 0.0}, a);
  Output o = interval(0.6);
  const BiasReference ref{true, 10.0, 50.0};
  v.apply(o, 50.0, IncrementExposure{0.0, std::numbers::pi / 2}, ref, ref);
  const double b = N_g * N_g / 10.0 * 0.36;
  EXPECT_NEAR(o.dth_var.x(), b * 8.0 / (std::numbers::pi * std::numbers::pi), 1e-9 * b);
  EXPECT_DOUBLE_EQ(o.dth_var.x(), o.dth_var.y());
  EXPECT_NEAR(o.dth_var.z(), b, 1e-9 * b);
  EXPECT_NEAR(o.dv_var.z(), 0.36 * 4e-4, 1e-12) << "the axial accelerometer: dt²·spread², never estimated";
}

TEST(IncrementVariance, PassThroughWithoutEstimatesCarriesThePrior) {
  // rm:false before anything is learned: the turn-on spread and the process, over dt².
  const TriadErrorModel gyro{N_g, 4.8481368e-5, 30.0, 1.7453293e-3};
  const TriadErrorModel acc{N_a, 2.941995e-4, 80.0, 1.96133e-2};
  const IncrementVariance v(gyro, acc);
  Output o = interval(0.5);
  v.apply(o, 10.0, IncrementExposure{0.5, 0.0}, BiasReference{}, BiasReference{});
  const double sg = gyro.gm_sigma(), sa = acc.gm_sigma();
  for (int k = 0; k < 3; ++k) {
    const double eg = N_g * N_g * 0.5 + 0.25 * (1.7453293e-3 * 1.7453293e-3 + sg * sg);
    const double ea = N_a * N_a * 0.5 + 0.25 * (1.96133e-2 * 1.96133e-2 + sa * sa);
    EXPECT_NEAR(o.dth_var[k], eg, 1e-12 * eg) << k;
    EXPECT_NEAR(o.dv_var[k], ea, 1e-12 * ea) << k;
  }
}

TEST(IncrementVariance, AMethodsExtraTermsAddPerAxis) {
  const IncrementVariance v(white_only(N_g), white_only(N_a));
  Output o = interval(0.01);
  IncrementExposure x{0.01, 0.0};
  x.dv_extra = Eigen::Vector3d(1e-6, 2e-6, 3e-6);
  x.dth_extra = Eigen::Vector3d(4e-9, 5e-9, 6e-9);
  v.apply(o, 100.0, x, BiasReference{true, 1e9, 100.0}, BiasReference{true, 1e9, 100.0});
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(o.dv_var[k], N_a * N_a * 0.01 + x.dv_extra[k], 1e-9 * o.dv_var[k]) << k;
    EXPECT_NEAR(o.dth_var[k], N_g * N_g * 0.01 + x.dth_extra[k], 1e-9 * o.dth_var[k]) << k;
  }
  EXPECT_NE(o.dv_var.x(), o.dv_var.y()) << "a vehicle's axes may differ: x and y are not tied";
}

TEST(ModeErrorEstimate, ARunningMeanBeyondItsNoiseFlooredAtZero) {
  ModeErrorEstimate m;
  EXPECT_TRUE(m.rate_var().isZero());
  const Vector6d quiet = Vector6d::Zero();
  Vector6d a = Vector6d::Constant(4.0);
  a(1) = -1.0;  // noise: below its share
  m.add(a, quiet);
  EXPECT_DOUBLE_EQ(m.rate_var()(0), 4.0) << "the first measurement is the mean";
  EXPECT_DOUBLE_EQ(m.rate_var()(1), 0.0) << "floored: a variance is never < 0";
  m.add(Vector6d::Zero(), quiet);
  EXPECT_DOUBLE_EQ(m.rate_var()(0), 3.0) << "weight 1/4 on the newest";
  for (int i = 0; i < 40; ++i) m.add(Vector6d::Zero(), quiet);
  EXPECT_LT(m.rate_var()(0), 1e-4) << "a braking is forgotten once it ends";
  Vector6d bad = Vector6d::Constant(1.0);
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  const Vector6d before = m.rate_var();
  m.add(bad, quiet);
  EXPECT_EQ(m.rate_var(), before) << "a non-finite measurement is not taken";
}

TEST(ModeErrorEstimate, WhatNoiseAloneLeavesIsNotAVariance) {
  // Measurements of pure noise: squares of N(0, 1) less their mean 1, spread √2.
  ModeErrorEstimate noise_only, moving;
  sim::Rng rng(11);
  double sum = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double u = rng.normal();
    noise_only.add(Vector6d::Constant(u * u - 1.0), Vector6d::Constant(std::sqrt(2.0)));
    moving.add(Vector6d::Constant(u * u - 1.0 + 50.0), Vector6d::Constant(std::sqrt(2.0)));
    sum += noise_only.rate_var()(0);
  }
  EXPECT_LT(sum / 4000.0, 0.1) << "a floor alone would keep ≈ 0.4 of the noise's share";
  EXPECT_NEAR(moving.rate_var()(0), 50.0, 5.0) << "a real error far beyond the noise is kept";
}

}  // namespace
}  // namespace rimu
