#pragma once
// The state changes the RM core reports (the `event` message): structured values, so that
// a consumer reads fields instead of parsing a sentence. The daemon words the sentence
// (daemon/event_text).
#include <cstdint>
#include <limits>

namespace rimu {

enum class RmEventKind : std::uint8_t {
  rotation_started,          ///< the platform turns
  rotation_stopped,          ///< the platform stood still stop_s
  rotation_stalled,          ///< cause: no_control_point | no_closure
  rotation_resumed,          ///< control points again after a stall
  rm_active,                 ///< rotation compensation active (rm: true)
  rm_inactive,               ///< cause: direction_changed | index_corrected
  tracking_lost,             ///< cause: closures_misfit | index_wrong_magnet | index_unknown
  tracking_regained,         ///< cause: index_found | index_corrected | from_rest (`start`: the next rest)
  index_acquired,            ///< magnet; cause: from_rest | from_wide
  direction_changed,         ///< direction
  axial_bias_estimated,      ///< value = bias [rad/s], seconds = locked time, earth_kept
  axial_calibration_skipped, ///< cause: too_little_locked
  axial_calibrated,          ///< value = bias, value2 = scale, revs, t0/t1 = revolution window
  axial_bias_updated,        ///< value = new bias, value2 = change [rad/s], seconds = standing time used
  axial_acc_estimated,       ///< value = the axial accelerometer's error [m/s²], seconds = standing time used; value2 = its σ from the tilts (an axis far from the vertical)
  magnets_calibrated,        ///< revs
  coupling_learned,          ///< value/value2 = gyro x/y coupling, revs; cause: from_lock | from_ripple
  vehicle_moving,            ///< the vehicle-dynamics detector: motion
  vehicle_standing,          ///< … standstill
  rm_degraded,               ///< cause: why (constants_unlearned | strong_motion | not_rotating | no_standstill | platform_misfit)
  rm_good,
  profile_learned,           ///< the platform's rate profile (RippleProfile) built: revs
  g_sensitivity_estimated,   ///< value/value2 = the in-plane gyros' g-sensitivity s, a [rad/s per m/s²], seconds = standing time used
  in_plane_scale_estimated,  ///< value = the in-plane accelerometers' common scale error (relative), seconds = standing time used
};
/// The last kind: move it when a kind is appended (range checks use it).
inline constexpr RmEventKind kLastRmEventKind = RmEventKind::in_plane_scale_estimated;
const char* to_string(RmEventKind kind);
/// After these the installation constants are worth saving (learned, or final at the
/// first vehicle motion).
bool teaches_installation(RmEventKind kind);

enum class RmCause : std::uint8_t {
  none,
  no_control_point,    ///< stalled: no control point where one was due
  no_closure,          ///< stalled: no reed closure for a revolution
  closures_misfit,     ///< lost: closures no longer fit the magnets
  index_wrong_magnet,  ///< lost: the wide (index) closure fell on another magnet
  index_unknown,       ///< lost: the platform was already turning at start, or rested off a magnet (`start`)
  index_found,         ///< regained: index magnet found
  index_corrected,     ///< re-anchored at the index magnet
  direction_changed,   ///< collecting a revolution in the new direction
  from_rest,           ///< index acquired from rest
  from_wide,           ///< index acquired from the wide closure
  too_little_locked,   ///< too little locked time before the first turn
  from_lock,           ///< coupling: locked vs rotating in-plane gyro means
  from_ripple,         ///< coupling: the joint ripple fit over standing revolutions
  constants_unlearned, ///< degraded: installation constants not learned yet
  strong_motion,       ///< degraded: vehicle motion too strong for the estimates
  not_rotating,        ///< degraded: rotation compensation inactive
  no_standstill,       ///< degraded: no standstill yet, estimates from a moving vehicle
  platform_misfit,     ///< degraded: the platform model no longer predicts the control points
  for_next_start,      ///< axial_acc_estimated: kept for the next start, not applied in this run
};
/// The last cause: move it when a cause is appended (range checks use it).
inline constexpr RmCause kLastRmCause = RmCause::for_next_start;
const char* to_string(RmCause cause);

/// A state change, reported once when it happens. Fields that a kind does not use keep
/// their defaults (NaN, -1, 0).
struct RmEvent {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double t = 0.0;
  RmEventKind kind = RmEventKind::rotation_started;
  RmCause cause = RmCause::none;
  int magnet = -1;
  int direction = 0;
  int revs = 0;
  double value = nan;
  double value2 = nan;
  double seconds = nan;
  double t0 = nan, t1 = nan;
  bool earth_kept = false;
};

}  // namespace rimu
