// HarmonicSums, BiasEstimator and CouplingEstimator against closed-form signals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rm/bias_estimator.hpp"
#include "core/rm/coupling_estimator.hpp"
#include "core/rm/coupling_learner.hpp"
#include "core/rm/installation.hpp"
#include "core/rm/harmonic_sums.hpp"

namespace rimu {
namespace {


// One revolution in `segs` segments, N samples, time-uniform with a rate ripple.
struct Rev {
  double omega = 2.618, ripple = 0.02, phase = 0.4;
  Eigen::Vector2d b_acc{0.02, -0.01}, b_gyr{0.003, 0.001};
  Eigen::Vector2d c_gyr{0.0044, -0.002}, lever{0.004, 0.001};
  Eigen::Vector2d v_gyr{1e-5, 2e-5};  // body-frame gyro signal
  Eigen::Vector2d f_body{9.81, 0.0};
  double gain_x = 1.0;  // accelerometer x scale (axes differ)
  void sample(double tau, double& theta, double& w, Eigen::Vector2d& acc, Eigen::Vector2d& gyr) const {
    theta = omega * tau + ripple * (std::sin(omega * tau + phase) - std::sin(phase));
    w = omega * (1.0 + ripple * std::cos(omega * tau + phase));
    const double c = std::cos(theta), s = std::sin(theta);
    const Eigen::Vector2d fS(c * f_body.x() + s * f_body.y(), -s * f_body.x() + c * f_body.y());
    const Eigen::Vector2d vS(c * v_gyr.x() + s * v_gyr.y(), -s * v_gyr.x() + c * v_gyr.y());
    acc = fS + b_acc - w * w * lever;
    acc.x() *= gain_x;
    gyr = vS + b_gyr + c_gyr * w;
  }
  // Segments: theta from 2π·k/segs to 2π·(k+1)/segs, samples at rate hz.
  std::vector<HarmonicSums> sums(int segs, double hz, double tau0 = 0.0) const {
    std::vector<HarmonicSums> out(static_cast<std::size_t>(segs));
    const double T = 2 * std::numbers::pi / omega;
    for (double tau = tau0; tau < tau0 + T; tau += 1.0 / hz) {
      double th, w;
      Eigen::Vector2d a, g;
      sample(tau, th, w, a, g);
      const int k = std::min(segs - 1, static_cast<int>((tau - tau0) / T * segs));
      // An axial force that changes (a tilted sensor's x/y read c·f_z): shifted as f_x is.
      out[static_cast<std::size_t>(k)].add(th, w, Eigen::Vector3d(a.x(), a.y(), 9.81 + 0.3 * std::sin(1.7 * tau)), g);
    }
    return out;
  }
};

TEST(HarmonicSums, ShiftAndMergeEqualDirectSums) {
  const Rev r;
  const auto segs = r.sums(4, 100.0);
  HarmonicSums all;
  for (const auto& s : segs) all.merge(s);
  const auto one = r.sums(1, 100.0)[0];
  HarmonicSums a = all, b = one;
  a.centre();
  b.centre();
  EXPECT_NEAR(a.n, b.n, 0.0);
  EXPECT_NEAR((a.gram_g - b.gram_g).norm(), 0.0, 1e-9 * b.gram_g.norm());
  EXPECT_NEAR((a.gram_a - b.gram_a).norm(), 0.0, 1e-9 * b.gram_a.norm());
  EXPECT_NEAR((a.m_ax - b.m_ax).norm(), 0.0, 1e-9 * b.m_ax.norm());
  EXPECT_NEAR((a.m_az - b.m_az).norm(), 0.0, 1e-9 * b.m_az.norm());
  EXPECT_NEAR(a.gram_g(0, 3), 0.0, 1e-9);
  EXPECT_NEAR(a.mean_g(), b.mean_g(), 1e-12);
}

TEST(FitAxis, ExactForTheModel) {
  // s = b + P cosθ + Q sinθ + c·q exactly → the fit returns them (Eq. of METHOD item 5).
  HarmonicSums h;
  for (int i = 0; i < 300; ++i) {
    const double th = 0.021 * i + 0.1 * std::sin(0.021 * i), w = 2.6 + 0.05 * std::cos(0.021 * i);
    const double q = w - 2.6;
    h.add(th, w, {0.3 + 2.0 * std::cos(th) - 1.0 * std::sin(th) + 0.7 * (w * w - 6.76), 0.0, 9.81},
          {-0.1 + 0.5 * std::cos(th) + 0.25 * std::sin(th) + 0.01 * q, 0.0});
  }
  h.centre();
  const Eigen::Vector4d g = fit_axis(h.gram_g, h.m_gx);
  EXPECT_NEAR(g(1), 0.5, 1e-9);
  EXPECT_NEAR(g(2), 0.25, 1e-9);
  EXPECT_NEAR(g(3), 0.01, 1e-7);
  EXPECT_NEAR(g(0), -0.1 + 0.01 * (h.mean_g() - 2.6), 1e-9);  // b at the window's mean rate
  const Eigen::Vector4d a = fit_axis(h.gram_a, h.m_ax);
  EXPECT_NEAR(a(3), 0.7, 1e-7);
  // No spread of q: the 3×3 fit, c = 0.
  HarmonicSums flat;
  for (int i = 0; i < 100; ++i) flat.add(0.0628 * i, 2.6, {1.0 + std::cos(0.0628 * i), 0.0, 9.81}, {0, 0});
  flat.centre();
  const Eigen::Vector4d f = fit_axis(flat.gram_a, flat.m_ax);
  EXPECT_NEAR(f(0), 1.0, 1e-9);
  EXPECT_EQ(f(3), 0.0);
}

TEST(BiasEstimator, HarmonicRemovesGravityLeakOfTheRippleMeanDoesNot) {
  Rev r;
  r.c_gyr.setZero();
  r.lever.setZero();
  for (BiasMethod m : {BiasMethod::harmonic, BiasMethod::mean}) {
    BiasEstimator be(m);
    for (const auto& s : r.sums(4, 100.0)) be.add_segment(s, std::numbers::pi / 2, 0.6, true);
    const auto sol = be.solve();
    ASSERT_TRUE(sol.has_value());
    const double err = (sol->acc_b3 - r.b_acc).norm();  // no coupling: the bias is b3
    if (m == BiasMethod::harmonic) {
      EXPECT_LT(err, 1e-9);
      EXPECT_LT((sol->gyr_b3 - r.b_gyr).norm(), 1e-12);
    } else {
      // Eq. 12 with a 2 % ripple: ~ripple/2 of g leaks (time-mean of cosθ ≠ 0).
      EXPECT_GT(err, 0.25 * 0.01 * 9.81);
      EXPECT_LT(err, 2.0 * 0.01 * 9.81);
    }
    EXPECT_NEAR(sol->period, 2 * std::numbers::pi / r.omega, 0.01);
  }
}

TEST(BiasEstimator, WindowNeedsARevolutionAndBreaks) {
  const Rev r;
  const auto s = r.sums(4, 100.0);
  BiasEstimator be(BiasMethod::harmonic);
  for (int k = 0; k < 3; ++k) be.add_segment(s[static_cast<std::size_t>(k)], std::numbers::pi / 2, 0.6, true);
  EXPECT_FALSE(be.window_complete());
  EXPECT_FALSE(be.solve().has_value());
  be.add_segment(s[3], std::numbers::pi / 2, 0.6, true);
  EXPECT_TRUE(be.window_complete());
  be.add_segment(s[0], std::numbers::pi / 2, 0.6, false);  // a gap
  EXPECT_FALSE(be.window_complete());
  // mean: 2π + one spacing (missed closure on the boundary) → no solution; harmonic: yes.
  BiasEstimator mean(BiasMethod::mean), harm(BiasMethod::harmonic);
  for (BiasEstimator* b : {&mean, &harm}) {
    b->add_segment(s[0], std::numbers::pi, 1.2, true);
    b->add_segment(s[1], std::numbers::pi / 2, 0.6, true);
    b->add_segment(s[2], std::numbers::pi, 1.2, true);
  }
  EXPECT_FALSE(mean.solve().has_value());
  EXPECT_TRUE(harm.solve().has_value());
  // Direction change breaks the window.
  BiasEstimator d(BiasMethod::harmonic);
  for (int k = 0; k < 3; ++k) d.add_segment(s[static_cast<std::size_t>(k)], std::numbers::pi / 2, 0.6, true);
  d.add_segment(s[3], -std::numbers::pi / 2, 0.6, true);
  EXPECT_FALSE(d.window_complete());
}

TEST(CouplingEstimator, JointFitFindsTheTiltWherePerAxisCannot) {
  Rev r;
  CouplingEstimator ce(8);
  for (int rev = 0; rev < 3; ++rev) {
    HarmonicSums w;
    for (const auto& s : r.sums(4, 100.0, rev * 2 * std::numbers::pi / r.omega)) w.merge(s);
    w.centre();
    Eigen::Matrix<double, 6, 1> x;
    Eigen::Matrix2d info;
    ASSERT_TRUE(CouplingEstimator::solve_window(w, x, info));
    EXPECT_NEAR(x(0), r.b_gyr.x() + r.c_gyr.x() * w.mean_g(), 1e-9);
    EXPECT_NEAR(x(2), r.c_gyr.x(), 1e-9);
    EXPECT_NEAR(x(3), r.c_gyr.y(), 1e-9);
    EXPECT_NEAR(x(4), r.v_gyr.x(), 1e-9);
    EXPECT_NEAR(x(5), r.v_gyr.y(), 1e-9);
    EXPECT_TRUE(ce.add_window(w));
  }
  EXPECT_NEAR(ce.c().x(), r.c_gyr.x(), 1e-9);
  EXPECT_NEAR(ce.c().y(), r.c_gyr.y(), 1e-9);
  // A steady rate: not observable, nothing changes.
  Rev steady = r;
  steady.ripple = 0.0;
  HarmonicSums w;
  for (const auto& s : steady.sums(4, 100.0)) w.merge(s);
  w.centre();
  EXPECT_FALSE(ce.add_window(w));
}

}  // namespace
// A coupling no installation has (|c| ≥ 0.1, InstallationCalibration::validate's limit) is
// not learned, neither from the ripple fit nor from the lock: installation() would save it,
// and the daemon ignores a calibration file that fails validation whole (magnet angles and
// axial scale with it). The ripple fit produces one from noise alone on a steady platform
// rate, where c is unobservable (found by tests/fuzz/rm_fuzz.cpp); here the data says so.
TEST(CouplingLearner, AnImpossibleCouplingIsNotLearned) {
  for (const double cx : {0.0044, 0.3}) {
    Rev r;
    r.c_gyr = {cx, -0.002};
    RmOptions o;
    CouplingLearner ripple(o);
    for (int rev = 0; rev < 3; ++rev) {
      BiasSolution sol;
      sol.valid = true;
      sol.first_seg = sol.last_seg = static_cast<std::uint64_t>(rev + 1);
      for (const auto& seg : r.sums(4, 100.0, rev * 2 * std::numbers::pi / r.omega)) sol.sums.merge(seg);
      sol.sums.centre();
      EXPECT_EQ(ripple.add_standing_window(sol), cx < 0.1) << cx;
    }
    EXPECT_EQ(ripple.valid(), cx < 0.1) << cx;
    if (ripple.valid()) {
      EXPECT_NEAR(ripple.c().x(), cx, 1e-9);
    }

    CouplingLearner lock(o);
    lock.set_lock(r.b_gyr, 30.0);
    BiasSolution sol;
    sol.valid = true;
    sol.first_seg = sol.last_seg = 1;
    sol.ref_g = r.omega;
    sol.gyr_b3 = r.b_gyr + r.c_gyr * r.omega;
    EXPECT_EQ(lock.add_standing_window(sol), cx < 0.1) << cx;
    EXPECT_EQ(lock.valid(), cx < 0.1) << cx;
    EXPECT_LT(lock.c().norm(), InstallationCalibration::max_gyr_coupling);
  }
}

}  // namespace rimu
