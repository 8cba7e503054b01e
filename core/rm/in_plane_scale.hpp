#pragma once
// The in-plane accelerometers' common scale error estimated at standstills against normal
// gravity on an axis near the horizontal (issue 19 item 4, "horizontal axis: say what is
// observable, and do that").
#include <Eigen/Core>

#include "core/rm/gravity_fit.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/standing_revolutions.hpp"

namespace rimu {

/**
 * @brief The in-plane accelerometers' common scale error s̄ = (s_x + s_y)/2 from quiet
 * standing segments, with the axis within `in_plane_scale_max_elevation_deg` of the
 * horizontal.
 *
 * Rotation modulates the difference of the two scale errors (it turns at 2θ in the body
 * frame) but not their mean: a common scale commutes with the rotation, so the de-rotated
 * in-plane force is (1 + s̄)·f_xy. On a vertical axis f_xy ≈ 0 standing and s̄ only scales
 * the vehicle's accelerations. On a horizontal axis gravity lies in the plane, and s̄·γ is
 * an error along gravity that no bias fit sees.
 *
 * Standing, |f| = γ (normal gravity at the site), so the in-plane magnitude must be
 * √(γ² − f_z²), and the body-frame mean's |f_xy| beyond it is s̄. The axial reading f_z
 * holds the axial accelerometer's error e_z, unobservable on this axis (AxialAccelerometer):
 * it costs s̄ an error of e_z·f_z/(γ² − f_z²), i.e. the output along gravity keeps
 * e_z·tan(elevation) (2 mg at 3°: 0.1 mg) instead of s̄·γ. Hence the elevation limit. The
 * boresight about the axis (a rotation of the in-plane pair) keeps |f| and stays
 * (docs/method-implementation.md, "Not done / limits").
 *
 * What counts as standing is StandingRevolutions': whole revolutions that agree, in blocks of
 * 10 s. Any acceleration lengthens |f| (a horizontal one by a²/2γ, along the axis or in
 * the plane), so a slow motion that the detector takes for standing would read as a positive
 * scale (380 ppm after 300 s of `gentle` driving on a lateral axis, measured, before those
 * rules). Once estimated, a block whose own mean says the scale moved beyond
 * `in_plane_scale_max_drift` is motion too, and closes the standstill: a false standstill at
 * a steady acceleration has a reference of its own, but reads |f| too long.
 *
 * The residuals are summed over the newest `axial_zupt_window_s` of standing time
 * (GatedResidual). Held while the vehicle moves (the caller adds quiet standing segments
 * only and interrupts the revolution otherwise); a first estimate beyond
 * `in_plane_scale_max_change`, or a later change beyond `in_plane_scale_max_drift`, is motion
 * the detector missed and is refused.
 */
class InPlaneScale {
 public:
  explicit InPlaneScale(const RmOptions& o);

  /// A quiet standing segment: its body-frame mean specific force, already corrected by the
  /// current estimate and by the axial accelerometer's `axial_acc` (AxialAccelerometer), and
  /// its duration [s]. True when the estimate changed.
  bool add(const Eigen::Vector3d& acc_mean, double duration, double axial_acc = 0.0);
  /// A segment that cannot be used (not quiet): the revolution so far goes.
  void interrupt();
  /// The vehicle moves: the standstill's reference goes too (the next standstill has its own).
  void end_standstill();
  /// A saved estimate (calibration.json) and the standing seconds behind it.
  void load(double scale, double seconds);

  GravityFitState state() const { return state_; }
  /// s̄ applied (relative: 1e-3 is 0.1 %); 0 until estimated.
  double scale() const { return scale_; }
  /// The quiet standing seconds behind it.
  double seconds() const { return seconds_; }
  /// Readings refused as motion: revolutions that disagreed with the one before, and changes
  /// beyond the limits.
  int rejected() const { return fit_.rejected() + revs_.disagreed() + refused_; }

 private:
  const RmOptions& o_;
  double gamma_ = 0.0;
  double max_fz_ = 0.0;  ///< γ·sin(max elevation)
  /// A confirmed block into the fit; true when the estimate changed.
  bool take(const StandingRevolutions::Block& b);
  StandingRevolutions revs_;
  int refused_ = 0;  ///< blocks refused as motion
  GatedResidual fit_;
  GravityFitState state_;
  double scale_ = 0.0;
  double seconds_ = 0.0;
  double axial_ = 0.0;  ///< the axial correction of the last segment (the blocks hold f_z as read)
};

}  // namespace rimu
