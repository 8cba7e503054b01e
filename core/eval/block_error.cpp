#include "core/eval/block_error.hpp"

#include <algorithm>
#include <cmath>

namespace rimu::eval {
namespace {

/// The truth's state over all of [t0, t1], or unknown when it changes inside.
Motion state_over(const MotionTimeline& m, double t0, double t1) {
  const std::vector<double>& c = m.change_times();
  const auto it = std::upper_bound(c.begin(), c.end(), t0);
  if (it != c.end() && *it < t1) return Motion::unknown;
  return m.at(t0);
}

/// Running sums of block errors, for their mean and spread.
struct Spread {
  std::size_t n = 0;
  Eigen::Vector3d sg = Eigen::Vector3d::Zero(), sg2 = sg, sa = sg, sa2 = sg;
  void add(const Eigen::Vector3d& g, const Eigen::Vector3d& acc) {
    ++n;
    sg += g;
    sg2 += g.cwiseAbs2();
    sa += acc;
    sa2 += acc.cwiseAbs2();
  }
  BlockSpread result() const {
    BlockSpread r;
    r.blocks = n;
    if (n == 0) return r;
    const double k = static_cast<double>(n);
    r.gyro_mean = sg / k;
    r.acc_mean = sa / k;
    // Population spread: the blocks are the whole of the window, not a sample of it.
    r.gyro_std = (sg2 / k - r.gyro_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    r.acc_std = (sa2 / k - r.acc_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    return r;
  }
};

}  // namespace

BlockErrors block_errors(const std::vector<RunOutput>& run, const Truth& truth, double a, double b,
                         double block_s) {
  BlockErrors out;
  out.block_s = block_s;
  out.noise_removed = truth.has_noise;
  out.drift_removed = truth.has_drift;
  if (!(block_s > 0.0) || truth.w.empty()) return out;
  Spread moving, standing;
  // The open block: its start, end and sums.
  bool open = false;
  double t0 = 0.0, t1 = 0.0, tau = 0.0;
  Eigen::Vector3d dth = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
  auto close = [&] {
    if (!(tau > 0.0)) return;
    Eigen::Vector3d eg = dth - truth.w.integral(t0, t1);
    Eigen::Vector3d ea = dv - truth.f.integral(t0, t1);
    if (truth.has_noise) {
      eg -= truth.nw.integral(t0, t1);
      ea -= truth.nf.integral(t0, t1);
    }
    if (truth.has_drift) eg -= truth.nb.integral(t0, t1);
    const Motion m = truth.has_standing ? state_over(truth.vehicle, t0, t1) : Motion::unknown;
    if (m == Motion::moving) moving.add(eg / tau, ea / tau);
    if (m == Motion::standing) standing.add(eg / tau, ea / tau);
  };
  for (const RunOutput& o : run) {
    const double s = o.t - o.dt;
    if (s < a || o.t > b) continue;
    // A pass-through output, or one that does not start where the block ends, drops the
    // block: its error would not be the compensation's over contiguous time.
    const bool contiguous = open && std::abs(s - t1) <= 1e-6 * std::max(1.0, o.dt);
    if (!o.rm || !(o.dt > 0.0) || (open && !contiguous)) {
      open = false;
      if (!o.rm || !(o.dt > 0.0)) continue;
    }
    if (!open) {
      open = true;
      t0 = s;
      tau = 0.0;
      dth.setZero();
      dv.setZero();
    }
    t1 = o.t;
    tau += o.dt;
    dth += o.dth;
    dv += o.dv;
    if (tau >= block_s * (1.0 - 1e-9)) {
      close();
      open = false;
    }
  }
  out.moving = moving.result();
  out.standing = standing.result();
  return out;
}

}  // namespace rimu::eval
