#include "core/eval/run_evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/units.hpp"

namespace rimu::eval {
namespace {

// n outputs of dt seconds from t = 0: dth = (w + dw)·dt, dv = (f + da)·dt, compensated from
// output `first_rm` on.
std::vector<RunOutput> steady_run(int n, double dt, const Eigen::Vector3d& w, const Eigen::Vector3d& dw,
                                  const Eigen::Vector3d& f, const Eigen::Vector3d& da, int first_rm = -1) {
  std::vector<RunOutput> run;
  for (int k = 0; k < n; ++k) {
    RunOutput r;
    r.t = (k + 1) * dt;
    r.dt = dt;
    r.dth = (w + dw) * dt;
    r.dv = (f + da) * dt;
    r.rm = first_rm >= 0 && k >= first_rm;
    run.push_back(r);
  }
  return run;
}

// A truth sampled every h seconds over [0, t_end] with constant ω and f.
Truth steady_truth(double t_end, double h, const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  Truth truth;
  for (int i = 0; i * h <= t_end + 1e-12; ++i) {
    truth.w.add(i * h, w);
    truth.f.add(i * h, f);
  }
  return truth;
}

const Eigen::Vector3d kF(0.0, 0.0, 9.8);

TEST(RunEvaluation, StaticBodyGivesTheMeanErrorsAndEq3) {
  const Eigen::Vector3d dw(1e-4, -2e-4, 3e-5), da(1e-3, 0.0, -2e-3);
  const auto run = steady_run(100, 0.5, Eigen::Vector3d::Zero(), dw, kF, da);
  TruthSource src;
  src.static_f = kF;
  const RunResult r = evaluate(run, src, 0.0, 50.0, nullptr);
  EXPECT_EQ(r.outputs, 100u);
  EXPECT_DOUBLE_EQ(r.a, 0.0);
  EXPECT_DOUBLE_EQ(r.b, 50.0);
  EXPECT_DOUBLE_EQ(r.covered, 50.0);
  EXPECT_TRUE(r.dw.isApprox(dw, 1e-12));
  EXPECT_TRUE(r.da.isApprox(da, 1e-9));
  // Eq. 3 at T = 50 s with g = 9.81: ε = Δω·T, ΔV = Δa·T + Δω·g·T²/2, ΔS = Δa·T²/2 + Δω·g·T³/6.
  EXPECT_NEAR(r.at_T.eps.x(), 5e-3, 1e-15);
  EXPECT_NEAR(r.at_T.dv.x(), 1e-3 * 50 + 1e-4 * 9.81 * 1250, 1e-9);
  EXPECT_NEAR(r.at_T.ds.z(), -2e-3 * 1250 + 3e-5 * 9.81 * 125000 / 6, 1e-6);
  EXPECT_FALSE(r.noise);
  EXPECT_FALSE(r.drift_eps);
  // One curve point per output, at the time since the window start.
  ASSERT_EQ(r.curve.size(), 100u);
  EXPECT_DOUBLE_EQ(r.curve.front().tau, 0.5);
  EXPECT_DOUBLE_EQ(r.curve.back().tau, 50.0);
  EXPECT_NEAR(r.curve[19].eps.y(), -2e-4 * 10.0, 1e-15);  // after 10 s
}

TEST(RunEvaluation, WindowStartsAtStartAndEndsAfterT) {
  const auto run = steady_run(100, 0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kF, Eigen::Vector3d::Zero());
  TruthSource src;
  src.static_f = kF;
  const RunResult r = evaluate(run, src, 10.0, 20.0, nullptr);
  EXPECT_DOUBLE_EQ(r.a, 10.0);
  EXPECT_DOUBLE_EQ(r.b, 30.0);
  EXPECT_EQ(r.outputs, 40u);
  EXPECT_NEAR(r.at_T.dv.norm(), 0.0, 1e-12);
  // A window after the last output holds nothing.
  const RunResult none = evaluate(run, src, 60.0, 20.0, nullptr);
  EXPECT_EQ(none.outputs, 0u);
  EXPECT_TRUE(none.curve.empty());
}

TEST(RunEvaluation, AShorterRunIsExtrapolatedToT) {
  const Eigen::Vector3d dw(2e-5, 0, 0);
  const auto run = steady_run(20, 0.5, Eigen::Vector3d::Zero(), dw, kF, Eigen::Vector3d::Zero());
  TruthSource src;
  src.static_f = kF;
  const RunResult r = evaluate(run, src, 0.0, 300.0, nullptr);
  EXPECT_DOUBLE_EQ(r.covered, 10.0);
  EXPECT_NEAR(r.at_T.eps.x(), 2e-5 * 300.0, 1e-15);  // the mean error over 10 s, carried to T
}

TEST(RunEvaluation, ScoresAgainstTheTruthsIntegralOverEachOutput) {
  // A turning body: the truth's ω is removed, what stays is the output's own error.
  const Eigen::Vector3d w(0.0, 0.0, 150.0 * deg_to_rad), dw(3e-5, -1e-5, 2e-4);
  const Eigen::Vector3d f(0.5, -0.2, 9.8), da(-1e-3, 2e-3, 0.0);
  const Truth truth = steady_truth(60.0, 0.01, w, f);
  const auto run = steady_run(100, 0.5, w, dw, f, da);
  TruthSource src;
  src.truth = &truth;
  const RunResult r = evaluate(run, src, 5.0, 40.0, &truth);
  EXPECT_DOUBLE_EQ(r.a, 5.0);
  EXPECT_DOUBLE_EQ(r.b, 45.0);
  EXPECT_TRUE(r.dw.isApprox(dw, 1e-9));
  EXPECT_TRUE(r.da.isApprox(da, 1e-9));
  EXPECT_FALSE(r.noise);  // the truth has no noise integrals
}

TEST(RunEvaluation, TheRealisedNoiseAndDriftShares) {
  // Realised gyro white noise as a constant 1e-5 rad/s over the whole run, accelerometer
  // noise 2e-4 m/s²; the bias instability 1e-5 rad/s until t = 20, 3e-5 rad/s after.
  Truth truth = steady_truth(60.0, 0.01, Eigen::Vector3d::Zero(), kF);
  const Eigen::Vector3d nw(1e-5, 1e-5, 1e-5), nf(2e-4, 0, 0), b1(1e-5, 1e-5, 1e-5), b2(3e-5, 3e-5, 3e-5);
  for (int i = 0; i <= 6000; ++i) {
    const double t = i * 0.01;
    truth.nw.add_integrated(t, nw * t);
    truth.nf.add_integrated(t, nf * t);
    truth.nb.add_integrated(t, t <= 20.0 ? Eigen::Vector3d(b1 * t) : Eigen::Vector3d(b1 * 20.0 + b2 * (t - 20.0)));
  }
  truth.has_noise = truth.has_drift = true;
  // Compensated from t = 10 (output 20 starts at 10 s).
  const auto run = steady_run(120, 0.5, Eigen::Vector3d::Zero(), nw + b2, kF, nf, 20);
  TruthSource src;
  src.truth = &truth;
  const double T = 30.0;
  RunEvents events;
  events.axial = AxialWindow{30.0, 40.0};
  const RunResult r = evaluate(run, src, window_start(run, std::nullopt), T, &truth, &events);
  EXPECT_DOUBLE_EQ(r.a, 30.0);  // 20 s after the first compensated output starts
  ASSERT_TRUE(r.noise);
  EXPECT_NEAR(r.noise->eps.x(), 1e-5 * T, 1e-12);
  EXPECT_NEAR(r.noise->dv.x(), 2e-4 * T + 1e-5 * 9.81 * T * T / 2, 1e-9);
  ASSERT_TRUE(r.drift_eps);
  // X/Y: the window's 3e-5 against the 1e-5 from the start to the first compensated
  // output (t = 10.5); Z: against the axial calibration's window [30, 40], also 3e-5.
  EXPECT_NEAR(r.drift_eps->x(), 2e-5 * T, 1e-12);
  EXPECT_NEAR(r.drift_eps->y(), 2e-5 * T, 1e-12);
  EXPECT_NEAR(r.drift_eps->z(), 0.0, 1e-12);
  ASSERT_TRUE(r.z_ref);
  EXPECT_DOUBLE_EQ(r.z_ref->t0, 30.0);

  // A standstill refresh of the axial bias before the window moves Z's reference to its
  // standing interval [15, 25], where the bias instability averages 2e-5 rad/s.
  events.refreshes.push_back({25.0, 10.0});
  const RunResult u = evaluate(run, src, 30.0, T, &truth, &events);
  ASSERT_TRUE(u.z_ref);
  EXPECT_DOUBLE_EQ(u.z_ref->t0, 15.0);
  EXPECT_DOUBLE_EQ(u.z_ref->t1, 25.0);
  EXPECT_NEAR(u.drift_eps->z(), (3e-5 - 2e-5) * T, 1e-12);
  EXPECT_NEAR(u.drift_eps->x(), 2e-5 * T, 1e-12);  // X/Y keep their reference
}

TEST(RunEvaluation, WindowStartDefaultsAndFrom) {
  const auto rotating = steady_run(40, 0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kF,
                                   Eigen::Vector3d::Zero(), 9);
  EXPECT_DOUBLE_EQ(window_start(rotating, std::nullopt), 4.5 + 20.0);
  EXPECT_DOUBLE_EQ(window_start(rotating, 3.0), 3.0);
  const auto locked = steady_run(40, 0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kF, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(window_start(locked, std::nullopt), 0.0);
}

TEST(RunEvaluation, AlignmentIsTheMeanSpecificForceOfTheFirstSeconds) {
  auto run = steady_run(40, 0.5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kF, Eigen::Vector3d::Zero());
  for (RunOutput& r : run)
    if (r.t > 10.0) r.dv *= 5.0;  // what comes after the first 10 s does not count
  EXPECT_TRUE(alignment_f(run).isApprox(kF, 1e-15));
  EXPECT_TRUE(alignment_f(run, 20.0).isApprox(kF * 3.0, 1e-12));  // 10 s of f, 10 s of 5f
  EXPECT_TRUE(alignment_f({}).isZero());
}

TEST(RunEvaluation, InPlaneAccelerometerError) {
  RunResult r;
  r.da = Eigen::Vector3d(3e-3, -4e-3, 1.0);  // Z does not count
  EXPECT_NEAR(acc_inplane_mg(r), std::sqrt(12.5e-6) * 1000.0 / 9.80665, 1e-12);
  EXPECT_NEAR(acc_inplane_worst_mg(r), 4e-3 * 1000.0 / 9.80665, 1e-12);
}

}  // namespace
}  // namespace rimu::eval
