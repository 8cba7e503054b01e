#pragma once
// The in-plane bias applied to the outputs: revolution windows averaged while the vehicle
// stands, held while it moves.
#include <Eigen/Core>

#include "core/rm/bias_estimator.hpp"

namespace rimu {

/// Why hold while moving: a bias error that is constant in S averages out in the body frame
/// over each revolution (METHOD.md "On a moving vehicle"), but one that changes from
/// window to window does not, and body motion near the platform frequency leaks into
/// each revolution's fit. So the bias follows standing windows with a memory of
/// `bias_revs` revolutions and is held while the vehicle moves; before any standing
/// window (a vehicle that never stood) it is the plain mean of every window so far.
///
/// It keeps the windows' 3-parameter intercepts b3 and their mean regressor u (the axial
/// rate for the gyros, its square for the accelerometers), so the bias at zero axial rate
/// consistent with any coupling c is b3 − c·u (BiasSolution) — a coupling learned later
/// re-bases it exactly.
class BiasTracker {
 public:
  BiasTracker(int bias_revs, int magnets);
  /// False when the window is not taken (held: a moving vehicle's after standing ones).
  bool add(const BiasSolution& sol, bool standing);
  void reset();
  bool valid() const { return n_ > 0; }
  bool standing_seen() const { return standing_seen_; }
  /// How many windows the estimate averages, as far as white noise goes: n for the plain
  /// mean, (2 − α)/α for the exponential memory.
  double windows() const;
  Eigen::Vector2d gyr_b0(const Eigen::Vector2d& c) const { return gyr_b3_ - c * gyr_u_; }
  Eigen::Vector2d acc_b0(const Eigen::Vector2d& c) const { return acc_b3_ - c * acc_u_; }
  /// The axial force averaged as acc_b3 is (its tilt share is in that bias).
  double acc_axial() const { return acc_z_b3_; }

 private:
  double alpha_;  // per window (one per control point)
  int n_ = 0, n_moving_ = 0, n_standing_ = 0;
  bool standing_seen_ = false;
  Eigen::Vector2d gyr_b3_ = Eigen::Vector2d::Zero(), acc_b3_ = Eigen::Vector2d::Zero();
  double gyr_u_ = 0.0, acc_u_ = 0.0, acc_z_b3_ = 0.0;
};

}  // namespace rimu
