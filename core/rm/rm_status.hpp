#pragma once
// What the RM core exposes about itself: state, estimates and counters (the `status`
// message), and the state changes it reports (the `event` message).
#include <limits>
#include <Eigen/Core>

#include <array>
#include <cstdint>

#include "core/rm/axial_accelerometer.hpp"
#include "core/rm/in_plane_scale.hpp"
#include "core/rm/gyro_g_sensitivity.hpp"
#include "core/rm/rm_event.hpp"

namespace rimu {

/// METHOD.md item 8. locked: not turning; spinup: turning, RM not yet active (index being
/// acquired or the first revolution being collected); rotating: RM active; stalled: no
/// control point where one was due; lost: magnet tracking lost.
enum class RmState { locked, spinup, rotating, stalled, lost };
const char* to_string(RmState state);

/// What the vehicle-dynamics detector says of the vehicle (not the platform).
enum class VehicleState { unknown, standing, moving };
const char* to_string(VehicleState state);

struct RmCounters {
  std::uint64_t samples = 0;
  std::uint64_t edges = 0;          ///< edges received
  std::uint64_t edges_ok = 0;       ///< closures accepted as control points
  std::uint64_t edges_debounced = 0;
  std::uint64_t closures_missed = 0;
  std::uint64_t closures_spurious = 0;
  std::uint64_t edges_lost = 0;     ///< reported lost by the source (seq gaps)
  std::uint64_t tracking_lost = 0;  ///< times tracking was lost
  std::uint64_t outputs = 0;
  std::uint64_t closures_rejected = 0;  ///< not a control point: began/ended standing still, broken edges
  std::uint64_t samples_nonfinite = 0;  ///< dropped
  std::uint64_t samples_out_of_order = 0;  ///< dropped
  std::uint64_t edges_out_of_order = 0;    ///< dropped (also non-finite edge times)
  std::uint64_t samples_clipped = 0;  ///< StatusWord clip bits; their segment is not used for the bias
  std::uint64_t gaps = 0;             ///< sample interval > gap_factor × nominal
  std::uint64_t buffer_overflows = 0; ///< a segment longer than the sample buffer
};

/// Adds every counter of `b` to `a` (the counters of engines that came one after another).
RmCounters& operator+=(RmCounters& a, const RmCounters& b);

/// The RM core's status: RmEngine::status assembles it when asked, from the engine's own
/// state and its components'.
struct RmStatus {
  RmState state = RmState::locked;
  std::uint64_t rev = 0;
  double period_s = 0.0;        ///< last revolution period (0: unknown)
  double rate_rad_s = 0.0;      ///< platform rate, signed (0: unknown)
  Eigen::Vector2d acc_bias = Eigen::Vector2d::Zero();  ///< x/y, sensor frame [m/s^2]
  Eigen::Vector2d gyr_bias = Eigen::Vector2d::Zero();  ///< x/y, sensor frame [rad/s]
  /// Per-sample coupling coefficients applied: x/y correction −c·(ω_z − ω̄) for the gyros
  /// [rad/s per rad/s], −c·(ω_z² − mean) for the accelerometers [m].
  Eigen::Vector2d gyr_coupling = Eigen::Vector2d::Zero();
  Eigen::Vector2d acc_coupling = Eigen::Vector2d::Zero();
  bool bias_valid = false;
  bool axial_bias_valid = false;
  double axial_bias = 0.0;      ///< [rad/s]
  bool axial_scale_valid = false;
  double axial_scale = 0.0;     ///< relative scale error (0.001 = 0.1 %)
  bool axis_vertical = false;   ///< from the locked accelerometer (axial calibration)
  bool earth_rate_kept = false; ///< the axial bias excludes the Earth's rate (latitude known, axis vertical)
  static constexpr int max_magnets = 16;
  int magnets = 4;
  std::array<double, max_magnets> magnet_angles{};  ///< [rad], magnet 0 = 0
  int magnet_revs = 0;          ///< revolutions averaged into the magnet angles
  bool index_acquired = false;
  int magnet = -1;              ///< magnet of the last control point (-1: none)
  int direction = 0;            ///< +1 / -1 turning direction of the platform, 0 unknown
  double last_cp_t = 0.0;       ///< time of the last control point
  VehicleState vehicle = VehicleState::unknown;
  bool rm_good = false;         ///< rm_quality: good (false: degraded, see rm_quality_reason)
  RmCause rm_quality_reason = RmCause::not_rotating;
  bool coupling_valid = false;  ///< the gyros' rate coupling is learned (or loaded)
  RmCause coupling_source = RmCause::none;  ///< from_lock | from_ripple (none: loaded or unknown)
  int coupling_revs = 0;        ///< standing revolutions behind the coupling
  bool calibration_loaded = false;  ///< saved installation constants in use
  int axial_bias_updates = 0;   ///< standstill updates of the axial bias since the start-up calibration
  double motion_ratio = 0.0;    ///< last segment's vibration: variance / standing variance (0: unknown)
  bool profile_valid = false;   ///< the platform's rate profile (RippleProfile) is learned or loaded
  int profile_revs = 0;         ///< standing revolutions behind it
  double platform_misfit_rad = 0.0;  ///< RMS of the platform model's error at the control points (0: unknown)
  const char* waiting_for = "";  ///< what the installation constants' learning waits for ("": nothing)
  /// The axial accelerometer's error (AxialAccelerometer): what it waits for or holds.
  GravityFitState axial_acc_state = GravityFitState::no_site;
  double axial_acc = 0.0;       ///< [m/s²] applied (b + k·γ)
  double axial_acc_s = 0.0;     ///< quiet standing seconds behind it
  /// [m/s²] with axial_acc_state `held`: the estimate kept for the next start (NaN: none)
  double axial_acc_next_start = std::numeric_limits<double>::quiet_NaN();
  /// The in-plane accelerometers' common scale error (InPlaneScale): what it waits for or holds.
  GravityFitState in_plane_scale_state = GravityFitState::no_site;
  double in_plane_scale = 0.0;    ///< applied (relative: 1e-3 is 0.1 %)
  double in_plane_scale_s = 0.0;  ///< quiet standing seconds behind it
  /// The in-plane gyros' unmodulated g-sensitivity (GyroGSensitivity).
  GSensitivityState g_sensitivity_state = GSensitivityState::no_site;
  Eigen::Vector2d g_sensitivity = Eigen::Vector2d::Zero();  ///< (s, a) applied [rad/s per m/s²]
  bool g_sensitivity_a_known = false;  ///< a was measured (the axis's azimuth was known)
  double g_sensitivity_s = 0.0;  ///< quiet standing seconds behind it
  /// Standstill readings the estimates refused as motion the detector missed: the axial gyro
  /// (revolutions that disagreed with the one before, AxialStillness, and readings beyond
  /// the filter's spread, AxialZupt), the axial accelerometer, the in-plane scale, the
  /// g-sensitivity.
  int refused_axial_gyro = 0;
  int refused_axial_acc = 0;
  int refused_in_plane_scale = 0;
  int refused_g_sensitivity = 0;
  RmCounters counters;
};

}  // namespace rimu
