#pragma once
// Where the sensor sits on the platform: the rotation axis in the sensor frame and the lever arm.
//
// The body frame B is the PLATFORM frame: its z axis is the rotation axis, its x axis points at
// magnet 0's nominal place (θ = 0). The sensor S sits on the platform with a mount tilt τ towards
// azimuth α: the rotation axis seen in S is
//   n_S = (sin τ cos α, sin τ sin α, cos τ)
// and T (= C_S^B at θ = 0) is the minimal rotation with T·n_S = z (a rotation by τ about
// n_S × z). The platform turns S about z:
//   C_S^B(θ) = Rz(θ)·T        (τ = 0: T = I and this is Rz(θ), paper Eq. (5))
// so the sensor sees the platform rate ω_BS^S = θ̇·n_S (= C_B^S θ̇ z), and a body vector that is
// fixed in B is seen the same by every tilt: a level standing vehicle with a vertical axis has
// f^B = (0, 0, g) whatever τ is.
//
// The IMU sits at r (frame S, constant) from a point on the axis. Relative to that point its
// acceleration in B is (ω = ω_IB^B the vehicle's rate, r_B = C_S^B r, e_z = (0, 0, 1)):
//   ω̇×r_B + ω×(ω×r_B) + 2ω×(θ̇ e_z×r_B) + θ̈ e_z×r_B + θ̇² e_z×(e_z×r_B)
// (tangential and centripetal terms of the platform, Coriolis and transport terms of the vehicle).
#include <Eigen/Core>

#include "core/sim/platform_motion.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

class PlatformGeometry {
 public:
  explicit PlatformGeometry(const PlatformOptions& options);

  /// Unit rotation axis n_S in sensor coordinates (in B it is z).
  const Eigen::Vector3d& axis_in_sensor() const { return axis_s_; }
  /// T = C_S^B(0): the sensor's mount tilt on the platform.
  const Eigen::Matrix3d& mount() const { return mount_; }
  const Eigen::Vector3d& lever_arm() const { return lever_arm_; }

  /// C_S^B at platform angle θ: Rz(θ)·T.
  Eigen::Matrix3d sensor_to_body(double theta) const;

  /// ω_BS^S: the platform's angular rate as the sensor sees it, θ̇·n_S.
  Eigen::Vector3d platform_rate(const PlatformState& s) const { return s.rate * axis_s_; }

  /// Specific force the lever arm adds, in B (see the header comment).
  Eigen::Vector3d lever_arm_acceleration(const PlatformState& s, const Eigen::Matrix3d& c_sb,
                                         const Eigen::Vector3d& w_ib, const Eigen::Vector3d& w_ib_dot) const;

 private:
  Eigen::Vector3d axis_s_;
  Eigen::Matrix3d mount_;
  Eigen::Vector3d lever_arm_;
};

}  // namespace rimu::sim
