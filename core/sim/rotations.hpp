#pragma once
// Rotation helpers for the simulator: elementary rotations, Rodrigues, Euler angles.
// Convention: a matrix C_A^B maps a vector's coordinates in frame A to frame B.
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "core/units.hpp"

namespace rimu::sim {

/// Right-handed rotation about x by `a` [rad]: the frame turned by a, C_rotated^original.
inline Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, c, -s, 0, s, c;
  return m;
}
inline Eigen::Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, 0, s, 0, 1, 0, -s, 0, c;
  return m;
}
inline Eigen::Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

/// Skew-symmetric matrix [v×]: skew(v) * w == v.cross(w).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Rotation by `angle` about the unit vector `axis` (Rodrigues):
/// R = I + sin(a) [n×] + (1 − cos(a)) [n×]².  With axis = z this is Rz(a), paper Eq. (5).
inline Eigen::Matrix3d axis_angle(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Matrix3d k = skew(axis);
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

/// C_B^L of a body with roll φ, pitch θ, yaw ψ w.r.t. local level: Rz(ψ)·Ry(θ)·Rx(φ)
/// (z-y-x sequence, angles in rad).
inline Eigen::Matrix3d body_to_level(double roll, double pitch, double yaw) {
  return rot_z(yaw) * rot_y(pitch) * rot_x(roll);
}

/// `a` wrapped to [−π, π).
inline double wrap_pi(double a) {
  double w = std::fmod(a + std::numbers::pi, two_pi);
  if (w < 0) w += two_pi;
  return w - std::numbers::pi;
}

}  // namespace rimu::sim
