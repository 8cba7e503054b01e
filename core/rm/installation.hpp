#pragma once
// Installation constants: what rimu learns about a platform while the vehicle stands and
// keeps across restarts (the state directory's calibration.json; config/calibration_file).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "core/expected.hpp"

namespace rimu {

/// The constants of one installation (platform + sensor + magnets). Each has its own
/// validity and the number of standing revolutions behind it (its confidence).
struct InstallationCalibration {
  static constexpr int max_magnets = 16;
  /// The largest gyro rate coupling |c| accepted (5.7° of tilt); larger is no installation.
  static constexpr double max_gyr_coupling = 0.1;
  /// The largest axial gyro scale error |s| accepted.
  static constexpr double max_axial_scale = 0.05;
  int magnets = 4;
  /// Magnet angles [rad] (magnet 0 = 0), from `magnet_revs` revolutions (0: not learned).
  std::array<double, max_magnets> magnet_angles{};
  int magnet_revs = 0;
  /// Axial gyro scale error (relative), from `axial_scale_revs` revolutions (0: not learned).
  double axial_scale = 0.0;
  int axial_scale_revs = 0;
  /// In-plane gyros' rate coupling [rad/s per rad/s], from `coupling_revs` standing
  /// revolutions (0: not learned).
  Eigen::Vector2d gyr_coupling = Eigen::Vector2d::Zero();
  int coupling_revs = 0;
  /// The platform's rate profile r(θ) = 1 + Σ_k (a_k cos kθ + b_k sin kθ), k = 1..8, as
  /// [a1, b1, …, a8, b8] (RippleProfile), from `profile_revs` standing revolutions
  /// (0: not learned). Files written before session 17 hold k = 1..3 (6 terms): the rest 0.
  static constexpr std::size_t profile_terms = 16;
  static constexpr std::size_t old_profile_terms = 6;
  /// The largest Σ|a_k| + |b_k| accepted: a rate that changes by half within a turn is no
  /// rotator (RippleProfile::max_ripple).
  static constexpr double max_profile_sum = 0.5;
  std::array<double, profile_terms> rate_profile{};
  int profile_revs = 0;
  /// The axial accelerometer's error b + k·γ [m/s²] (AxialAccelerometer), from
  /// `axial_acc_s` seconds of quiet standing (0: not learned). A sensor's turn-on bias
  /// differs from one power-on to the next: the start value, replaced at the first standstill.
  static constexpr double max_axial_acc = 0.5;  ///< [m/s²] larger is no MTi-1 (51 mg)
  double axial_acc = 0.0;
  double axial_acc_s = 0.0;
  /// The in-plane accelerometers' common scale error s̄ (relative) (InPlaneScale), from
  /// `in_plane_scale_s` seconds of quiet standing on a horizontal axis (0: not learned).
  static constexpr double max_in_plane_scale = 0.01;  ///< larger is no MTi-1 (1 %)
  double in_plane_scale = 0.0;
  double in_plane_scale_s = 0.0;
  /// The in-plane gyros' unmodulated g-sensitivity (s, a) [rad/s per m/s²] (GyroGSensitivity),
  /// a sensor constant, with the standing seconds each term rests on (0: not learned).
  static constexpr double max_g_sensitivity = 8.9e-5;  ///< [rad/s per m/s²] 0.05 °/s/g
  Eigen::Vector2d g_sensitivity = Eigen::Vector2d::Zero();
  Eigen::Vector2d g_sensitivity_s = Eigen::Vector2d::Zero();

  bool any() const {
    return magnet_revs > 0 || axial_scale_revs > 0 || coupling_revs > 0 || profile_revs > 0 || axial_acc_s > 0.0 ||
           in_plane_scale_s > 0.0 || g_sensitivity_s.maxCoeff() > 0.0;
  }
  /// nullopt when usable with `expected_magnets` magnets; otherwise the field and what is wrong.
  Expected<void> validate(int expected_magnets) const;
};

}  // namespace rimu
