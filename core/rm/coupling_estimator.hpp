#pragma once
// The gyros' rate coupling from the joint x/y model, averaged over revolutions
// (docs/method-implementation.md, "Rate coupling").
#include <Eigen/Core>
#include <cstdint>

#include "core/rm/harmonic_sums.hpp"

namespace rimu {

/// Mount tilt and axis misalignment put c·ω_z into the in-plane gyros (c constant).
/// With a once-per-revolution rate ripple, q = ω_z − mean is itself nearly a cos/sin of θ,
/// so a per-axis fit cannot tell c·q from the body-frame signal: the per-axis c is noise.
/// Jointly the two are distinct: a body-frame vector v appears in the sensor frame as
/// (ω_x + iω_y) = e^{−iθ}·v (turning one way), c·q as a term in both e^{±iθ}. This fits
///   ω_x = b_x + c_x·q + cosθ·v_x + sinθ·v_y
///   ω_y = b_y + c_y·q − sinθ·v_x + cosθ·v_y
/// per revolution window (6×6 normal equations from the same sums), and averages c over
/// revolutions with the information matrix (Schur complement) as weight and a memory of
/// `revs` revolutions (exponential forgetting). Only for the gyros: for the accelerometers
/// the axes' ~0.1 % scale difference puts 0.1 % of gravity into e^{+iθ}, which the joint
/// model would take for coupling (METHOD.md item 5).
class CouplingEstimator {
 public:
  explicit CouplingEstimator(int revs);
  /// A revolution window's centred sums; windows must not overlap (the caller ensures).
  /// Returns true when c changed.
  bool add_window(const HarmonicSums& centred);
  void reset();
  bool valid() const { return valid_; }
  const Eigen::Vector2d& c() const { return c_; }

  /// The joint per-window solution [b_x, b_y, c_x, c_y, v_x, v_y] and c's information.
  static bool solve_window(const HarmonicSums& centred, Eigen::Matrix<double, 6, 1>& x,
                           Eigen::Matrix2d& info);

 private:
  double lambda_;
  Eigen::Matrix2d info_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d h_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d c_ = Eigen::Vector2d::Zero();
  bool valid_ = false;
};

}  // namespace rimu
