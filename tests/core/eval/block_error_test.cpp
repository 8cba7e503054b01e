// Errors that follow the motion: the spread of block errors, moving and standing apart.
#include "core/eval/block_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/units.hpp"

namespace rimu::eval {
namespace {

const Eigen::Vector3d kStandingF(0.0, 0.0, 9.8);
constexpr double kOutputDt = 0.01;

/// A body at rest for t < 20 s, then moving until 40 s (the truth's `standing`), ω = 0 and
/// f = kStandingF throughout; the truth sampled at the outputs' times.
Truth truth_40s() {
  Truth t;
  for (int i = 0; i <= 4000; ++i) {
    t.w.add(i * kOutputDt, Eigen::Vector3d::Zero());
    t.f.add(i * kOutputDt, kStandingF);
  }
  t.vehicle.set(0.0, Motion::standing);
  t.vehicle.set(20.0, Motion::moving);
  t.has_standing = true;
  return t;
}

/// 40 s of outputs every kOutputDt: a constant error c plus, while moving, a square wave of ±e
/// that turns every 2 s (an error that follows the motion and has no mean over 4 s).
std::vector<RunOutput> run_40s(const Eigen::Vector3d& c, const Eigen::Vector3d& e) {
  std::vector<RunOutput> run;
  for (int k = 0; k < 4000; ++k) {
    RunOutput o;
    o.t = (k + 1) * kOutputDt;
    o.dt = kOutputDt;
    const double mid = o.t - 0.5 * kOutputDt;
    const double sign = mid < 20.0 ? 0.0 : (static_cast<int>(std::floor(mid / 2.0)) % 2 == 0 ? 1.0 : -1.0);
    const Eigen::Vector3d err = c + sign * e;
    o.dth = err * kOutputDt;
    o.dv = (kStandingF + 10.0 * err) * kOutputDt;
    o.rm = true;
    run.push_back(o);
  }
  return run;
}

TEST(BlockErrors, SpreadShowsAnErrorThatFollowsTheMotionAndItsMeanTheBias) {
  const Eigen::Vector3d c(1e-5, -2e-5, 3e-5), e(4e-5, 0.0, -1e-5);
  const BlockErrors b = block_errors(run_40s(c, e), truth_40s(), 0.0, 40.0, 2.0);
  EXPECT_EQ(b.standing.blocks, 10u);
  EXPECT_EQ(b.moving.blocks, 10u);
  // Standing: the bias alone, no spread.
  EXPECT_TRUE(b.standing.gyro_mean.isApprox(c, 1e-9));
  EXPECT_LT(b.standing.gyro_std.norm(), 1e-12);
  // Moving: the same mean (the square wave has none), its amplitude as the spread.
  EXPECT_TRUE(b.moving.gyro_mean.isApprox(c, 1e-9));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.moving.gyro_std(k), std::abs(e(k)), 1e-12) << k;
    EXPECT_NEAR(b.moving.acc_std(k), 10.0 * std::abs(e(k)), 1e-9) << k;
  }
  EXPECT_FALSE(b.noise_removed);
  // Blocks of 4 s hold a whole wave: the spread is gone, which is why the blocks are short.
  const BlockErrors b4 = block_errors(run_40s(c, e), truth_40s(), 0.0, 40.0, 4.0);
  EXPECT_LT(b4.moving.gyro_std.norm(), 1e-12);
}

TEST(BlockErrors, TheRealisedWhiteNoiseIsTakenOut) {
  // The run's error is the truth's own realised noise: nothing is left beyond it.
  auto run = run_40s(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  Truth truth = truth_40s();
  Eigen::Vector3d nw = Eigen::Vector3d::Zero(), nf = Eigen::Vector3d::Zero();
  truth.nw.add_integrated(0.0, nw);
  truth.nf.add_integrated(0.0, nf);
  for (std::size_t k = 0; k < run.size(); ++k) {
    const double s = std::sin(0.37 * static_cast<double>(k)) * 1e-4;
    const Eigen::Vector3d n(s, -s, 0.5 * s);
    run[k].dth += n * kOutputDt;
    run[k].dv += 3.0 * n * kOutputDt;
    nw += n * kOutputDt;
    nf += 3.0 * n * kOutputDt;
    truth.nw.add_integrated(run[k].t, nw);
    truth.nf.add_integrated(run[k].t, nf);
  }
  truth.has_noise = true;
  const BlockErrors kept = block_errors(run, truth_40s(), 0.0, 40.0, 2.0);
  EXPECT_GT(kept.moving.gyro_std.x(), 1e-7);
  const BlockErrors b = block_errors(run, truth, 0.0, 40.0, 2.0);
  EXPECT_TRUE(b.noise_removed);
  EXPECT_LT(b.moving.gyro_std.norm(), 1e-12);
  EXPECT_LT(b.moving.acc_std.norm(), 1e-10);
  EXPECT_LT(b.standing.gyro_mean.norm(), 1e-12);
}

TEST(BlockErrors, GapsPassThroughAndMotionChangesDropTheirBlocks) {
  auto run = run_40s(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1e-5));
  run[150].rm = false;                    // inside the block [0, 2): dropped, the next starts after it
  run.erase(run.begin() + 2500);          // a lost output at 25 s: the block around it is dropped
  const Truth truth = truth_40s();
  const BlockErrors b = block_errors(run, truth, 0.0, 40.0, 2.0);
  // Standing: [1.51, 3.51), …, a block across 20 s (neither), then moving blocks re-cut at
  // the gap.
  EXPECT_EQ(b.standing.blocks + b.moving.blocks, 17u) << b.standing.blocks << " + " << b.moving.blocks;
  EXPECT_EQ(b.standing.blocks, 9u);
  // A window that starts later: only its blocks.
  const BlockErrors late = block_errors(run_40s(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), truth, 30.0,
                                        40.0, 2.0);
  EXPECT_EQ(late.standing.blocks, 0u);
  EXPECT_EQ(late.moving.blocks, 5u);
  // No truth samples, or no block length: nothing.
  EXPECT_EQ(block_errors(run, Truth{}, 0.0, 40.0, 2.0).moving.blocks, 0u);
  EXPECT_EQ(block_errors(run, truth, 0.0, 40.0, 0.0).moving.blocks, 0u);
}

}  // namespace
}  // namespace rimu::eval
