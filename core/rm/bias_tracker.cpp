#include "core/rm/bias_tracker.hpp"

#include <algorithm>

namespace rimu {

BiasTracker::BiasTracker(int bias_revs, int magnets)
    : alpha_(1.0 / std::max(1, std::max(1, bias_revs) * std::max(1, magnets))) {}

void BiasTracker::reset() {
  n_ = 0;
  n_moving_ = 0;
  n_standing_ = 0;
  standing_seen_ = false;
}

double BiasTracker::windows() const {
  const int n = standing_seen_ ? n_standing_ : n_moving_;
  return std::min(static_cast<double>(n), (2.0 - alpha_) / alpha_);
}

bool BiasTracker::add(const BiasSolution& sol, bool standing) {
  if (!sol.valid) return false;
  const double ug = sol.ref_g + sol.gamma_g, ua = sol.ref_a + sol.gamma_a;
  double w;
  if (standing) {
    // The first standing window after windows of a moving vehicle replaces them.
    ++n_standing_;
    w = std::max(alpha_, 1.0 / n_standing_);
    standing_seen_ = true;
  } else {
    if (standing_seen_) return false;  // hold
    ++n_moving_;
    w = 1.0 / n_moving_;
  }
  gyr_b3_ += w * (sol.gyr_b3 - gyr_b3_);
  acc_b3_ += w * (sol.acc_b3 - acc_b3_);
  acc_z_b3_ += w * (sol.acc_z_b3 - acc_z_b3_);
  gyr_u_ += w * (ug - gyr_u_);
  acc_u_ += w * (ua - acc_u_);
  ++n_;
  return true;
}

}  // namespace rimu
