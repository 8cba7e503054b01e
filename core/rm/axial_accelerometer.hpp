#pragma once
// The axial accelerometer's error estimated at standstills against normal gravity (issue 19
// item 4): rotation modulates the in-plane accelerometers only, so the axial one's bias and
// scale error stay in the output unless the site's gravity tells them.
#include <optional>

#include <Eigen/Core>

#include "core/rm/gravity_fit.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/standing_revolutions.hpp"
#include "core/rm/tilted_gravity_fit.hpp"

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
 * unbounded, so this estimate is taken only within `axial_acc_max_tilt_deg` of the vertical.
 * Beyond it the error is observable only from standstills at different tilts, jointly with
 * the in-plane accelerometers' common scale (TiltedGravityFit; docs/method-implementation.md
 * "The axial accelerometer"). Once that fit knows e to half its prior spread it is applied
 * (`rm.axial_acc_tilted` now) or held for the next start (next_start: a step of a horizontal
 * bias mid-drive is an error for a GNSS/INS filter that has calibrated the old one).
 * `unobservable` until then (a level road: every standstill at the same tilt).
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
  /// current estimate and by the in-plane scale `in_plane_scale` (InPlaneScale), its duration
  /// and end time [s]. The change of the estimate to apply now, if there is one. Near the
  /// vertical a change larger than `axial_acc_max_change` (the first estimate: a turn-on
  /// bias) or, once there is an estimate (`have_estimate`), `axial_acc_max_drift` (what the
  /// bias moves between standstills) is not taken (motion the detector missed): the sums
  /// restart, and this standstill gives no more. Beyond the tilt limit the tilted fit's gate
  /// decides that.
  std::optional<double> add(const Eigen::Vector3d& acc_mean, double duration, bool have_estimate = false,
                            double t = 0.0, double in_plane_scale = 0.0);
  /// A segment that cannot be used (not quiet): the revolution so far goes.
  void interrupt() { revs_.interrupt(); }
  /// The vehicle moves: the next standstill has its own reference.
  void end_standstill() { revs_.end_standstill(); }
  /// The estimate applied now (a saved one from calibration.json, or what add handed out):
  /// the segments' means are compared as read.
  void load(double value) {
    value_ = value;
    tilted_.load(value);
  }
  double value() const { return value_; }

  /// Normal gravity at the site [m/s²] (0 without a latitude).
  double gravity() const { return gamma_; }
  bool site_known() const { return gamma_ > 0.0; }
  /// The axis was last seen within the tilt limit, or beyond it with the tilted fit informed
  /// (true until a segment says otherwise).
  bool observable() const { return near_vertical_ || tilted_.informed(); }
  /// The axis was last seen beyond the tilt limit: the estimate is the tilted fit's.
  bool tilted() const { return !near_vertical_; }
  const TiltedGravityFit& tilted_fit() const { return tilted_; }
  /// With `rm.axial_acc_tilted` next_start: the tilted fit's estimate once informed, kept
  /// for the next start (value() stays what this run applies).
  std::optional<double> held() const { return held_; }
  /// The standing seconds behind the estimate.
  double seconds() const { return tilted() ? tilted_.seconds() : fit_.seconds(); }
  /// What the estimate is worth in seconds of white noise on the axis (its variance N²/this):
  /// near the vertical the standing seconds, beyond the limit far fewer (the tilts' lever).
  double reference_seconds() const { return tilted() ? tilted_.equivalent_seconds() : fit_.seconds(); }
  /// Readings refused as motion: revolutions that disagreed, and changes beyond the limits.
  int rejected() const { return fit_.rejected() + revs_.disagreed() + tilted_.refused(); }

 private:
  std::optional<double> add_tilted(const Eigen::Vector3d& f, double duration, double t, double in_plane_scale);

  const RmOptions& o_;
  double gamma_ = 0.0;
  double min_cos_ = 0.0;  ///< cos(max tilt)
  StandingRevolutions revs_;
  GatedResidual fit_;
  bool near_vertical_ = true;  ///< the axis was last seen within the tilt limit
  std::optional<double> held_;
  TiltedGravityFit tilted_;
  double value_ = 0.0;  ///< the estimate applied
};

}  // namespace rimu
