#pragma once
// The axial accelerometer's error estimated at standstills against normal gravity (issue 19
// item 4): rotation modulates the in-plane accelerometers only, so the axial one's bias and
// scale error stay in the output unless the site's gravity tells them.
#include <optional>

#include <Eigen/Core>

#include "core/rm/gravity_fit.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/standing_revolutions.hpp"

namespace rimu {

/**
 * @brief The axial accelerometer's error e = b + k·γ (bias + scale error × gravity; one
 * number at one attitude) from quiet standing segments.
 *
 * Standing, the specific force is gravity's: |f| = γ(φ, h) (normal gravity, Somigliana with
 * the free-air gradient, earth::normal_gravity). The in-plane components are RM-corrected
 * (their errors modulated away), so the axial one must be f_z = ±√(γ² − f_x² − f_y²) and the
 * segment's mean axial reading beyond that is the error. Its sensitivity to an in-plane error
 * δ is δ·tan(tilt): at a vertical axis none, at 45° one to one, at a horizontal axis (f_z ≈ 0)
 * unbounded, so the estimate is taken only within `axial_acc_max_tilt_deg` of the vertical.
 * On a horizontal axis the error is observable only from standstills at different tilts
 * (docs/method-implementation.md "The axial accelerometer"); there gravity tells the
 * in-plane accelerometers' common scale instead (InPlaneScale). `unobservable`: the axis is
 * more than `axial_acc_max_tilt_deg` from the vertical.
 *
 * What counts as standing is StandingRevolutions': whole revolutions that agree, in blocks of
 * 10 s. A car cruising on a smooth road, which the vehicle detector at 1000 Hz can take for
 * standing, heaves by ±5 mg at 0.3–2 Hz, and a steady acceleration a reads k·a² more on
 * springs that pitch by k·a: 0.5 mg of error after 300 s of `gentle` driving, measured, when
 * every standing segment counted. The blocks' residuals are summed over the newest
 * `axial_zupt_window_s` of standing time (older ones fade) and re-based after each update, as
 * AxialZupt does for the gyro. Held while the vehicle moves (the caller adds quiet standing
 * segments only, interrupts the revolution on any other, and ends the standstill on motion).
 */
class AxialAccelerometer {
 public:
  explicit AxialAccelerometer(const RmOptions& o);

  /// A quiet standing segment: its body-frame mean specific force, already corrected by the
  /// current estimate, and its duration [s]. The change of the estimate to apply now, if
  /// there is one. A change larger than `axial_acc_max_change` (the first estimate: a
  /// turn-on bias) or, once there is an estimate (`have_estimate`), `axial_acc_max_drift`
  /// (what the bias moves between standstills) is not taken (motion the detector missed): the
  /// sums restart, and this standstill gives no more.
  std::optional<double> add(const Eigen::Vector3d& acc_mean, double duration, bool have_estimate = false);
  /// A segment that cannot be used (not quiet): the revolution so far goes.
  void interrupt() { revs_.interrupt(); }
  /// The vehicle moves: the next standstill has its own reference.
  void end_standstill() { revs_.end_standstill(); }
  /// The estimate applied now (a saved one from calibration.json, or what add handed out):
  /// the segments' means are compared as read.
  void load(double value) { value_ = value; }
  double value() const { return value_; }

  /// Normal gravity at the site [m/s²] (0 without a latitude).
  double gravity() const { return gamma_; }
  bool site_known() const { return gamma_ > 0.0; }
  /// The axis was last seen within the tilt limit (true until a segment says otherwise).
  bool observable() const { return observable_; }
  double seconds() const { return fit_.seconds(); }
  /// Readings refused as motion: revolutions that disagreed, and changes beyond the limits.
  int rejected() const { return fit_.rejected() + revs_.disagreed(); }

 private:
  const RmOptions& o_;
  double gamma_ = 0.0;
  double min_cos_ = 0.0;  ///< cos(max tilt)
  StandingRevolutions revs_;
  GatedResidual fit_;
  bool observable_ = true;
  double value_ = 0.0;  ///< the estimate applied
};

}  // namespace rimu
