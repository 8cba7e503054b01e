#include "daemon/event_text.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/units.hpp"

namespace rimu {
namespace {

const char* cause_text(RmCause c) {
  switch (c) {
    case RmCause::none: return "";
    case RmCause::no_control_point: return "no control point where one was due";
    case RmCause::no_closure: return "no reed closure for a revolution";
    case RmCause::closures_misfit: return "closures no longer fit the magnets";
    case RmCause::index_wrong_magnet: return "the wide (index) closure fell on another magnet";
    case RmCause::index_unknown:
      return "index unknown: the platform was already turning at start, or came to rest off a magnet (its next rest on magnet 0 regains it; or use reed.index wide)";
    case RmCause::index_found: return "index magnet found";
    case RmCause::index_corrected: return "re-anchored at the index magnet";
    case RmCause::direction_changed: return "direction changed: collecting a revolution";
    case RmCause::from_rest: return "from rest";
    case RmCause::from_wide: return "from the wide closure";
    case RmCause::too_little_locked: return "too little locked time before the first turn";
    case RmCause::from_lock: return "from the locked and the turning in-plane gyro means";
    case RmCause::from_ripple: return "from the rate ripple over standing revolutions";
    case RmCause::constants_unlearned:
      return "installation constants (rate coupling, axial scale, platform rate profile) not learned yet: let the vehicle stand while the platform turns, or keep a state directory";
    case RmCause::strong_motion: return "vehicle motion too strong for the estimates (vibration far above the sensor noise)";
    case RmCause::not_rotating: return "rotation compensation inactive";
    case RmCause::no_standstill: return "no standstill yet: the bias comes from a moving vehicle";
    case RmCause::platform_misfit:
      return "the platform's rate no longer follows its learned profile between control points (the rotator changes speed, or the profile is another platform's): the platform angle between control points errs; a standstill relearns the profile";
    case RmCause::for_next_start:
      return "kept for the next start, not applied in this run (rm.axial_acc_tilted next_start; now applies it at once)";
  }
  return "";
}

}  // namespace

std::string event_detail(const RmEvent& ev) {
  switch (ev.kind) {
    case RmEventKind::rotation_started: return "the platform turns";
    case RmEventKind::rotation_stopped: return "the platform stands still";
    case RmEventKind::rotation_resumed: return "control points again";
    case RmEventKind::rm_active: return "rotation compensation active";
    case RmEventKind::rm_good: return "rotation compensation at full accuracy";
    case RmEventKind::vehicle_moving: return "the vehicle moves: installation constants and bias held";
    case RmEventKind::vehicle_standing: return "the vehicle stands: estimates follow the revolutions again";
    case RmEventKind::index_acquired:
      return fmt::format("{}: first control point at magnet {}", cause_text(ev.cause), ev.magnet);
    case RmEventKind::direction_changed: return ev.direction > 0 ? "now turning positive" : "now turning negative";
    case RmEventKind::axial_bias_estimated:
      return fmt::format("axial gyro bias {:+.3f} deg/h from {:.3f} s locked{}", ev.value * rad_s_to_deg_h, ev.seconds,
                         ev.earth_kept ? " (Earth's rate kept)" : "");
    case RmEventKind::axial_calibrated:
      return fmt::format("axial bias {:+.3f} deg/h, scale error {:+.5f} % over {} revolutions from t={:.4f} s to t={:.4f} s",
                         ev.value * rad_s_to_deg_h, ev.value2 * 100.0, ev.revs, ev.t0, ev.t1);
    case RmEventKind::axial_bias_updated:
      return fmt::format("axial bias {:+.3f} deg/h ({:+.3f} deg/h) at a standstill, from {:.1f} s standing", ev.value * rad_s_to_deg_h,
                         ev.value2 * rad_s_to_deg_h, ev.seconds);
    case RmEventKind::axial_acc_estimated:
      if (std::isfinite(ev.value2))
        return fmt::format("axial accelerometer error {:+.3f} ± {:.3f} mg from the standstills' tilts, {:.1f} s standing{}{}",
                           ev.value / standard_gravity * 1e3, ev.value2 / standard_gravity * 1e3, ev.seconds,
                           ev.cause == RmCause::none ? "" : ": ", cause_text(ev.cause));
      return fmt::format("axial accelerometer error {:+.3f} mg against normal gravity, from {:.1f} s standing",
                         ev.value / standard_gravity * 1e3, ev.seconds);
    case RmEventKind::magnets_calibrated: return fmt::format("magnet angles from {} revolution(s)", ev.revs);
    case RmEventKind::in_plane_scale_estimated:
      return fmt::format("in-plane accelerometers' common scale error {:+.0f} ppm against normal gravity, from {:.1f} s standing",
                         ev.value * 1e6, ev.seconds);
    case RmEventKind::g_sensitivity_estimated:
      return fmt::format("gyro g-sensitivity {:+.5f}, {:+.5f} deg/s/g (along gravity, across it) at a standstill, from {:.1f} s standing",
                         ev.value * rad_to_deg * standard_gravity, ev.value2 * rad_to_deg * standard_gravity, ev.seconds);
    case RmEventKind::profile_learned:
      return fmt::format("platform rate profile from {} standing revolutions: ripple {:.2f} % rms", ev.revs,
                         ev.value * 100.0);
    case RmEventKind::coupling_learned:
      return fmt::format("gyro rate coupling [{:+.6f}, {:+.6f}] {} ({} revolutions)", ev.value, ev.value2,
                         cause_text(ev.cause), ev.revs);
    case RmEventKind::rotation_stalled:
    case RmEventKind::rm_inactive:
    case RmEventKind::tracking_lost:
    case RmEventKind::tracking_regained:
    case RmEventKind::axial_calibration_skipped:
    case RmEventKind::rm_degraded: return cause_text(ev.cause);
  }
  return "";
}

nlohmann::json event_fields(const RmEvent& ev) {
  nlohmann::json j = nlohmann::json::object();
  auto put = [&](const char* key, double v) {
    if (std::isfinite(v)) j[key] = v;
  };
  if (ev.cause != RmCause::none) j["reason"] = to_string(ev.cause);
  if (ev.magnet >= 0) j["magnet"] = ev.magnet;
  if (ev.direction != 0) j["direction"] = ev.direction;
  switch (ev.kind) {
    case RmEventKind::axial_bias_estimated:
      put("axial_bias", ev.value);
      put("locked_s", ev.seconds);
      j["earth_rate_kept"] = ev.earth_kept;
      break;
    case RmEventKind::axial_calibrated:
      put("axial_bias", ev.value);
      put("axial_scale", ev.value2);
      j["revs"] = ev.revs;
      if (std::isfinite(ev.t0) && std::isfinite(ev.t1)) j["window"] = {ev.t0, ev.t1};
      break;
    case RmEventKind::axial_bias_updated:
      put("axial_bias", ev.value);
      put("change", ev.value2);
      put("standing_s", ev.seconds);
      break;
    case RmEventKind::axial_acc_estimated:
      put("axial_acc", ev.value);
      put("standing_s", ev.seconds);
      if (std::isfinite(ev.value2)) put("sigma", ev.value2);  // the tilted fit's
      break;
    case RmEventKind::g_sensitivity_estimated:
      if (std::isfinite(ev.value) && std::isfinite(ev.value2)) j["g_sensitivity"] = {ev.value, ev.value2};
      put("standing_s", ev.seconds);
      break;
    case RmEventKind::in_plane_scale_estimated:
      put("in_plane_scale", ev.value);
      put("standing_s", ev.seconds);
      break;
    case RmEventKind::magnets_calibrated: j["revs"] = ev.revs; break;
    case RmEventKind::profile_learned:
      j["revs"] = ev.revs;
      put("ripple_rms", ev.value);
      break;
    case RmEventKind::coupling_learned:
      if (std::isfinite(ev.value) && std::isfinite(ev.value2)) j["gyr_coupling"] = {ev.value, ev.value2};
      j["revs"] = ev.revs;
      break;
    default: break;
  }
  return j;
}

}  // namespace rimu
