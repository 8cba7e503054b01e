#include "core/rm/rm_event.hpp"

namespace rimu {

const char* to_string(RmEventKind kind) {
  switch (kind) {
    case RmEventKind::rotation_started: return "rotation_started";
    case RmEventKind::rotation_stopped: return "rotation_stopped";
    case RmEventKind::rotation_stalled: return "rotation_stalled";
    case RmEventKind::rotation_resumed: return "rotation_resumed";
    case RmEventKind::rm_active: return "rm_active";
    case RmEventKind::rm_inactive: return "rm_inactive";
    case RmEventKind::tracking_lost: return "tracking_lost";
    case RmEventKind::tracking_regained: return "tracking_regained";
    case RmEventKind::index_acquired: return "index_acquired";
    case RmEventKind::direction_changed: return "direction_changed";
    case RmEventKind::axial_bias_estimated: return "axial_bias_estimated";
    case RmEventKind::axial_calibration_skipped: return "axial_calibration_skipped";
    case RmEventKind::axial_calibrated: return "axial_calibrated";
    case RmEventKind::axial_bias_updated: return "axial_bias_updated";
    case RmEventKind::axial_acc_estimated: return "axial_acc_estimated";
    case RmEventKind::magnets_calibrated: return "magnets_calibrated";
    case RmEventKind::coupling_learned: return "coupling_learned";
    case RmEventKind::vehicle_moving: return "vehicle_moving";
    case RmEventKind::vehicle_standing: return "vehicle_standing";
    case RmEventKind::rm_degraded: return "rm_degraded";
    case RmEventKind::rm_good: return "rm_good";
    case RmEventKind::profile_learned: return "profile_learned";
    case RmEventKind::g_sensitivity_estimated: return "g_sensitivity_estimated";
    case RmEventKind::in_plane_scale_estimated: return "in_plane_scale_estimated";
  }
  return "?";
}

bool teaches_installation(RmEventKind kind) {
  return kind == RmEventKind::coupling_learned || kind == RmEventKind::axial_calibrated ||
         kind == RmEventKind::magnets_calibrated || kind == RmEventKind::vehicle_moving ||
         kind == RmEventKind::profile_learned ||
         kind == RmEventKind::g_sensitivity_estimated || kind == RmEventKind::in_plane_scale_estimated;
}

const char* to_string(RmCause cause) {
  switch (cause) {
    case RmCause::none: return "none";
    case RmCause::no_control_point: return "no_control_point";
    case RmCause::no_closure: return "no_closure";
    case RmCause::closures_misfit: return "closures_misfit";
    case RmCause::index_wrong_magnet: return "index_wrong_magnet";
    case RmCause::index_unknown: return "index_unknown";
    case RmCause::index_found: return "index_found";
    case RmCause::index_corrected: return "index_corrected";
    case RmCause::direction_changed: return "direction_changed";
    case RmCause::from_rest: return "from_rest";
    case RmCause::from_wide: return "from_wide";
    case RmCause::too_little_locked: return "too_little_locked";
    case RmCause::from_lock: return "from_lock";
    case RmCause::from_ripple: return "from_ripple";
    case RmCause::constants_unlearned: return "constants_unlearned";
    case RmCause::strong_motion: return "strong_motion";
    case RmCause::not_rotating: return "not_rotating";
    case RmCause::no_standstill: return "no_standstill";
    case RmCause::platform_misfit: return "platform_misfit";
    case RmCause::for_next_start: return "for_next_start";
  }
  return "none";
}

}  // namespace rimu
