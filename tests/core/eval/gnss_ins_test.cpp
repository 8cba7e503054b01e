// The aided navigation yardstick: the GNSS/INS filter calibrates sensor errors that a drive
// makes observable, and an outage after it drifts from what the filter could not calibrate.
#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/gnss_ins.hpp"
#include "core/eval/nav_evaluation.hpp"
#include "tests/core/eval/simulated_drive.hpp"

namespace rimu::eval {
namespace {

const Eigen::Vector3d gyro_bias = Eigen::Vector3d(0.05, -0.1, 0.03) * deg_to_rad;      // [rad/s]
const Eigen::Vector3d acc_bias = Eigen::Vector3d(2.0, -1.5, 3.0) * 1e-3 * standard_gravity;  // [m/s²]
const Eigen::Vector3d gyro_scale(500e-6, -300e-6, 800e-6);

/// The truth's increments as a sensor with constant biases and scale errors gives them.
std::vector<NavIncrement> with_errors(std::vector<NavIncrement> inc) {
  for (NavIncrement& k : inc) {
    k.dth = k.dth.cwiseProduct(Eigen::Vector3d::Ones() + gyro_scale) + gyro_bias * k.dt;
    k.dv += acc_bias * k.dt;
  }
  return inc;
}

const NavTruth& drive() {
  static const NavTruth truth = shared_simulated_drive(50.45, sim::Mounting::vertical, 220.0);
  return truth;
}

TEST(GnssIns, AidedDrivingCalibratesTheSensorErrors) {
  const NavTruth& truth = drive();
  ASSERT_TRUE(truth.first_moving);
  const std::vector<NavIncrement> inc = with_errors(truth_increments(truth));
  auto it = inc.begin();
  while (it->t - it->dt < *truth.first_moving) ++it;
  GnssInsFilter filter(truth.state_at(it->t - it->dt), truth.earth, GnssInsTuning{});
  double next_fix = it->t - it->dt + 1.0;
  for (; it != inc.end(); ++it) {
    filter.predict(it->dth, it->dv, it->dt);
    if (it->t >= next_fix - 1e-9) {
      filter.update_position(truth.state_at(it->t).pos);
      next_fix += 1.0;
    }
  }
  // After ~200 s of driving with turns every error above is seen: the level gyros' through
  // the tilt they cause, the vertical gyro's through the heading (which accelerating shows),
  // the accelerometers' through velocity (level ones separated from tilt by the turns).
  // Measured: gyro bias off by ≤ 2e-4 °/s; accelerometer bias by ≤ 0.007 mg, the vertical one
  // 0.12 mg (with f_z ≈ g its bias and scale factor are nearly one number).
  const Eigen::Vector3d bg_err = (filter.gyro_bias() - gyro_bias) * rad_to_deg;
  const Eigen::Vector3d ba_err = (filter.acc_bias() - acc_bias) / (1e-3 * standard_gravity);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(bg_err[i]), 0.005) << "gyro " << i << ": " << bg_err.transpose() << " °/s";
    EXPECT_LT(std::abs(ba_err[i]), 0.3) << "acc " << i << ": " << ba_err.transpose() << " mg";
  }
  // The vertical gyro's scale through the turns (measured 0.44e-3 of the 0.8e-3).
  EXPECT_LT(std::abs(filter.gyro_scale().z() - gyro_scale.z()), 0.6 * gyro_scale.z());
  // The filter keeps the truth (exact fixes here): measured 0.1 mm and 0.002° at the end.
  const Eigen::Matrix<double, 5, 1> e = nav_error_components(filter.state(), truth.state_at(inc.back().t));
  EXPECT_LT(std::hypot(e[0], e[1]), 0.1);
  EXPECT_LT(std::abs(e[4]) * rad_to_deg, 0.05);
  // The covariance stays symmetric and positive.
  const GnssInsFilter::Matrix& p = filter.covariance();
  EXPECT_LT((p - p.transpose()).cwiseAbs().maxCoeff(), 1e-12 * p.cwiseAbs().maxCoeff());
  EXPECT_GT(p.diagonal().minCoeff(), 0.0);
}

TEST(GnssIns, AnOutageDriftsLessThanTheSameErrorsFreeInertial) {
  const NavTruth& truth = drive();
  const std::vector<NavIncrement> exact = truth_increments(truth), biased = with_errors(exact);
  const double start = *truth.first_moving, outage = start + 150.0;
  AidingOptions aid;
  aid.seed = 3;
  const std::vector<double> horizons = {30.0, 60.0};
  const auto aided = evaluate_outages(biased, truth, start, {outage}, horizons, aid);
  ASSERT_EQ(aided.size(), 1u);
  ASSERT_TRUE(aided[0].at[1]);
  EXPECT_NEAR(aided[0].start, outage, 0.011);
  const auto free = evaluate_nav(biased, truth, {aided[0].start}, horizons);
  ASSERT_TRUE(free[0].at[1]);
  // Free-inertial the 0.1 °/s level bias and mg biases give hundreds of metres in 60 s; the
  // calibrated filter a few metres at most. Measured: 626 m against 5.4 m.
  EXPECT_GT(free[0].at[1]->pos_h, 100.0);
  EXPECT_LT(aided[0].at[1]->pos_h, 0.02 * free[0].at[1]->pos_h);
  // On the truth's exact increments what drifts is what the filter could not tell from the
  // noise its model gives the sensor (0.007 °/s/√Hz, 120 µg/√Hz) and from the GNSS's 2 cm:
  // its tilt and level biases at the outage, a few metres after 60 s (measured 5.8 m; with
  // micrometre GNSS fixes, centimetres: the model then has almost nothing to misread).
  const auto clean = evaluate_outages(exact, truth, start, {outage}, horizons, aid);
  ASSERT_TRUE(clean[0].at[1]);
  EXPECT_LT(clean[0].at[1]->pos_h, 10.0);
  AidingOptions exact_fixes = aid;
  exact_fixes.tuning.gnss_horizontal = exact_fixes.tuning.gnss_vertical = 1e-6;
  const auto noiseless = evaluate_outages(exact, truth, start, {outage}, horizons, exact_fixes);
  EXPECT_LT(noiseless[0].at[1]->pos_h, 0.1);  // measured 5 cm
  // The same GNSS draws every time.
  const auto again = evaluate_outages(biased, truth, start, {outage}, horizons, aid);
  EXPECT_EQ(again[0].at[1]->pos_h, aided[0].at[1]->pos_h);
  aid.seed = 4;
  EXPECT_NE(evaluate_outages(biased, truth, start, {outage}, horizons, aid)[0].at[1]->pos_h, aided[0].at[1]->pos_h);
}

TEST(GnssIns, OutagesPastTheDataAreReportedWithWhatTheyReached) {
  const NavTruth& truth = drive();
  const std::vector<NavIncrement> inc = truth_increments(truth);
  const double start = *truth.first_moving;
  // Two outages: one inside the data, one whose 60 s horizon is beyond its end; unsorted.
  const auto w = evaluate_outages(inc, truth, start, {start + 190.0, start + 100.0}, {30.0, 60.0}, AidingOptions{});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_LT(w[0].start, w[1].start);
  EXPECT_TRUE(w[0].at[1]);
  EXPECT_FALSE(w[1].at[1]);
  // Nothing without GNSS epochs, nothing when the filter would start after the data.
  AidingOptions never;
  never.gnss_period_s = 0.0;
  EXPECT_TRUE(evaluate_outages(inc, truth, start, {start + 100.0}, {30.0}, never).empty());
  EXPECT_TRUE(evaluate_outages(inc, truth, truth.t.back() + 1.0, {truth.t.back() + 2.0}, {30.0}, AidingOptions{}).empty());
}

}  // namespace
}  // namespace rimu::eval
