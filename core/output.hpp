#pragma once
// The compensated output of the RM core: one record per published `imu` message.
#include <Eigen/Core>
#include <cstdint>

#include "core/device_time.hpp"

namespace rimu {

/// Output modes (METHOD.md "Output modes"; INTERFACES.md `rm.mode`).
enum class RmMode { paper, increment, continuous };

/// Compensated IMU data in the body frame B (platform rotation removed).
struct Output {
  DeviceNs t_ns = 0;  ///< device time at the end of the interval [ns]
  double dt = 0.0;    ///< interval covered [s]
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();  ///< mean specific force [m/s^2], frame B
  Eigen::Vector3d gyr = Eigen::Vector3d::Zero();  ///< mean angular rate [rad/s], frame B
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();   ///< velocity increment = acc * dt [m/s]
  Eigen::Vector3d dth = Eigen::Vector3d::Zero();  ///< angle increment = gyr * dt [rad]
  RmMode mode = RmMode::increment;
  bool rm = false;          ///< rotation compensation active (false: pass-through)
  std::uint64_t rev = 0;    ///< revolution count
  int cp = -1;              ///< magnet index of the closing control point; -1: none (continuous)
  /// Variances of dth [rad²] and dv [(m/s)²] per axis (IncrementVariance); unknown when
  /// !has_var.
  bool has_var = false;
  Eigen::Vector3d dth_var = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_var = Eigen::Vector3d::Zero();
};

const char* to_string(RmMode mode);

}  // namespace rimu
