#pragma once
// Options of the RM core: the `rm` and `reed` config sections (INTERFACES.md) plus `site`.
// The ranges of the keys the config file has live in its schema (config/daemon_config.cpp,
// in the file's units); validate() holds the rules that span fields and the ranges of the
// tuning constants without a key.
#include <cstddef>
#include <optional>
#include <string>

#include "core/expected.hpp"
#include "core/output.hpp"

namespace rimu {

enum class BiasMethod { harmonic, mean };   ///< `rm.bias`
enum class IndexAcquisition { start, wide };  ///< `reed.index`

/// How the coupling of the platform rate into the in-plane sensors is removed per sample
/// (docs/method-implementation.md, "Rate coupling"). `rm.coupling`.
enum class CouplingMethod {
  joint,  ///< gyros: tilt coefficient from the joint x/y (counter-rotating) fit, averaged over revolutions; accelerometers: none
  axis,   ///< the per-axis fit's own coefficient (METHOD.md item 5 literally), gyros and accelerometers
  none    ///< fit it, but subtract only the bias
};

const char* to_string(BiasMethod m);
const char* to_string(IndexAcquisition m);
const char* to_string(CouplingMethod m);

/// What a device sample's Acceleration/RateOfTurn is (`sensor.sampling`, INTERFACES.md):
/// the value at its time stamp, or the mean over its output interval ending there (Xsens'
/// strapdown integration below the internal rate; DeltaQ/DeltaV divided by the interval).
enum class Sampling { point, mean };
/// `rm.axial_acc_tilted`: the axial accelerometer far from the vertical, from standstills at
/// different tilts (TiltedGravityFit): not at all, estimated and kept for the next start, or
/// applied at once.
enum class TiltedAxialAcc { off, next_start, now };

struct RmOptions {
  // --- rm ---
  RmMode mode = RmMode::increment;
  int points = 4;  ///< control points used per revolution: 1 | 2 | 4
  BiasMethod bias = BiasMethod::harmonic;
  bool axial_calibration = true;   ///< METHOD.md item 7
  bool magnet_calibration = true;  ///< METHOD.md item 4
  double passthrough_period_s = 0.5;  ///< max interval of rm:false outputs when not rotating
  double axial_bias_window_s = 60.0;  ///< max locked time averaged for the axial bias (the newest)
  double axial_bias_margin_s = 0.5;   ///< locked time left out before the detected motion (ramp)
  double axial_bias_min_s = 1.0;      ///< less locked time than this: no axial calibration
  int axial_scale_revs = 8;           ///< whole revolutions for the axial scale (19 s at 150 °/s)
  CouplingMethod coupling = CouplingMethod::joint;
  int coupling_revs = 400;            ///< memory (revolutions) of the ripple-based coupling average
  double coupling_lock_max_s = 120.0;  ///< standing windows this long after the lock count for the lock-based coupling (its reference ages with the bias drift)
  int coupling_lock_revs = 8;         ///< standing revolutions after a lock for the lock-based coupling (19 s at 150 °/s: its error is the bias drift since the lock, which grows after that)
  int bias_revs = 8;                  ///< memory (revolutions) of the in-plane bias while standing
  double vertical_tolerance_deg = 5.0;  ///< axis counts as vertical within this of gravity

  // --- reed ---
  int magnets = 4;  ///< magnets per revolution, equally spaced nominally
  IndexAcquisition index = IndexAcquisition::start;
  double debounce_s = 0.003;   ///< edges closer than this to the previous edge are bounce
  double stall_factor = 2.0;   ///< stalled after this many expected intervals without a closure
  double index_tolerance = 0.25;   ///< accepted step error, fraction of the magnet spacing
  double wide_ratio = 1.6;         ///< `wide`: index closure ≥ this × median closure width
  double min_width_ratio = 0.3;    ///< closures narrower than this × median are spurious
  double motion_threshold_rad_s = 0.1;  ///< |axial rate| above this: the platform turns
  double stop_s = 1.0;             ///< not turning this long: locked again

  // --- vehicle dynamics (docs/method-implementation.md, "On a moving vehicle") ---
  double gyro_noise_density = 1.2217305e-4;  ///< [rad/s/√Hz] (`sensor.gyro`, MTi-1: 0.007 °/s/√Hz)
  double acc_noise_density = 1.1767980e-3;   ///< [m/s²/√Hz] (`sensor.acc`, MTi-1: 120 µg/√Hz)
  Sampling sampling = Sampling::mean;        ///< `sensor.sampling` of Acceleration/RateOfTurn (a mean is de-rotated at its mid-angle)
  double hr_delay_s = 0.0;                   ///< `sensor.hr_delay_s`: AccelerationHR/RateOfTurnHR hold at t − this
  // --- the rest of the sensor model, for the increments' variances (IncrementVariance) ---
  double gyro_bias_instability = 4.8481368e-5;  ///< [rad/s] ADEV floor (`sensor.gyro.bias_instability_dph`, MTi-1: 10 °/h)
  double gyro_bias_corr_time_s = 30.0;          ///< Gauss–Markov correlation time (as rimu-sim's)
  double gyro_bias_spread = 1.7453293e-3;       ///< [rad/s] 1σ of the turn-on bias, the prior (`turn_on_bias_spread_dps`: 0.1 °/s)
  double acc_bias_instability = 2.941995e-4;    ///< [m/s²] (`sensor.acc.bias_instability_mg`, MTi-1: 0.03 mg)
  double acc_bias_corr_time_s = 80.0;
  double acc_bias_spread = 1.96133e-2;          ///< [m/s²] (`turn_on_bias_spread_mg`: 2 mg)
  double standstill_revs = 2.0;      ///< quiet revolutions before the vehicle counts as standing
  double vibration_sigmas = 5.0;     ///< a segment's vibration beyond the standing noise by this many σ: moving
  double still_rate_rad_s = 0.003;   ///< standing: mean body rate of a segment below this
  double still_force_m_s2 = 0.03;    ///< standing: mean specific force within this of the standstill's
  double rough_ratio = 25.0;         ///< vibration variance ≥ this × the noise: strong motion (rm_quality)
  bool ripple_phase = true;          ///< phase from the platform model (control points + rate profile), not the gyro
  /// The platform model's RMS error at the control points above which it misfits (rm_quality
  /// degraded: platform_misfit; good again below half of it) [rad]. Clean closures give
  /// ~0.001°, bouncing ones (reed-faults) 0.1–0.4°, a speed change degrees.
  double platform_misfit_rad = 0.5 * 3.14159265358979323846 / 180.0;
  bool axial_zupt = true;            ///< refresh the axial bias at standstills (zero angular rate)
  double axial_zupt_window_s = 60.0; ///< standing time the axial accelerometer's estimate averages (the newest)
  double axial_zupt_max_rad_s = 3.5e-4;  ///< larger changes are not taken (0.02 °/s)
  /// The axial accelerometer's error (bias + scale × γ) from standstills against normal
  /// gravity (AxialAccelerometer; needs `latitude_deg`): `rm.axial_acc`.
  bool axial_acc = true;
  double axial_acc_max_tilt_deg = 45.0;  ///< the axis within this of the vertical: observable
  double axial_acc_max_change = 0.5;     ///< [m/s²] a larger first estimate is not taken (51 mg: motion)
  double axial_acc_max_drift = 0.02;     ///< [m/s²] once estimated, larger changes are not taken (2 mg: warm-up and drift are less)
  /// Beyond `axial_acc_max_tilt_deg`, the axial accelerometer from standstills at different
  /// tilts jointly with the in-plane common scale (TiltedGravityFit): `rm.axial_acc_tilted`.
  /// `next_start` keeps the outputs' correction through the run (a GNSS/INS filter that has
  /// calibrated the bias would take a step for an error) and saves the estimate for the next.
  TiltedAxialAcc axial_acc_tilted = TiltedAxialAcc::next_start;
  /// The in-plane accelerometers' common scale error from standstills against normal gravity
  /// on an axis near the horizontal (InPlaneScale; needs `latitude_deg`): `rm.in_plane_scale`.
  bool in_plane_scale = true;
  /// The axis within this of the horizontal: observable. The axial accelerometer's error e_z
  /// leaves e_z·tan(elevation) along gravity (`rm.in_plane_scale_max_elevation_deg`).
  double in_plane_scale_max_elevation_deg = 3.0;
  double in_plane_scale_max_change = 0.005;  ///< a larger first estimate is not taken (0.5 %: 5 mg, motion)
  double in_plane_scale_max_drift = 0.001;   ///< once estimated, larger changes are not taken (0.1 %: 1 mg)
  /// The in-plane gyros' g-sensitivity that the rotation does not modulate (a horizontal or
  /// tilted axis), from standstills against the Earth's rate (GyroGSensitivity; needs
  /// `latitude_deg`, and `axis_azimuth_deg` for its second term): `rm.g_sensitivity`.
  bool g_sensitivity = true;
  /// 1σ of each element of the gyros' g-sensitivity, the estimate's prior [rad/s per m/s²]
  /// (`sensor.gyro.g_sensitivity_spread_dps_per_g`: 0.001 °/s/g).
  double gyro_g_sensitivity_spread = 1.7797405e-6;

  // --- input / buffers ---
  double gap_factor = 3.0;           ///< sample interval > this × nominal: a gap
  double max_sample_rate_hz = 1000.0;  ///< sizes the sample buffer
  double max_rev_period_s = 10.0;      ///< slowest revolution handled (≥ 0.1 rev/s)

  // --- site ---
  std::optional<double> latitude_deg;  ///< lets axial calibration keep the Earth's rate
  double height_m = 0.0;  ///< `site.height_m` (ellipsoidal): normal gravity for AxialAccelerometer
  /// Azimuth of the platform axis (+z) from north towards east, for an axis that is not
  /// vertical: with the latitude, the axial calibration keeps the Earth's axial rate
  /// ω_ie·(sin φ·sin el + cos φ·cos el·cos az) (el from the locked specific force).
  std::optional<double> axis_azimuth_deg;
  /// The accelerometers' offset from the platform axis in S (x, y) [m], measured on the
  /// installation (0: not known). Turning at ω_z they read the centripetal −ω_z²·r on top
  /// of the specific force; at a constant rate that is a constant in S (the bias fit takes
  /// it), but the vehicle's yaw changes ω_z: 2·Ω·ψ̇·r, 0.5 mg for 4 mm at 150 °/s in a
  /// 15 °/s turn. Known, it is removed per sample (Correction::acc_c = −r).
  Eigen::Vector2d lever_arm_m = Eigen::Vector2d::Zero();

  /// nullopt when the rules across fields hold (magnets a multiple of points, the buffer's
  /// size, axial_bias_min_s within the window) and the tuning constants without a config
  /// key are in range; otherwise the member at fault (config/ finds its key in the file)
  /// and what is wrong. A key's own range is the config schema's.
  Expected<void> validate() const;

  /// Samples the engine's ring buffer holds: one slowest revolution at the highest rate.
  std::size_t buffer_capacity() const;
};

}  // namespace rimu
