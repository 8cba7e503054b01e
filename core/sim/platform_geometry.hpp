#pragma once
// Where the sensor sits on the platform: the rotation axis in the body frame and the lever arm.
//
// The body frame B is the sensor frame S while the platform stands at θ = 0 (magnet 0's
// nominal place; METHOD.md). The platform turns S about its axis n (a unit vector, the same in
// B and S): C_S^B(θ) = rotation by θ about n — with no mount tilt n = z and this is Rz(θ),
// paper Eq. (5). A mount tilt τ tilts n away from z towards azimuth α in the x/y plane.
//
// The IMU sits at r (frame S, constant) from a point on the axis. Relative to that point its
// acceleration in B is (ω = ω_IB^B the vehicle's rate, r_B = C_S^B r):
//   ω̇×r_B + ω×(ω×r_B) + 2ω×(θ̇ n×r_B) + θ̈ n×r_B + θ̇² n×(n×r_B)
// (tangential and centripetal terms of the platform, Coriolis and transport terms of the vehicle).
#include <Eigen/Core>

#include "core/sim/platform_motion.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

class PlatformGeometry {
 public:
  explicit PlatformGeometry(const PlatformOptions& options);

  /// Unit rotation axis n (B and S coordinates alike).
  const Eigen::Vector3d& axis() const { return axis_; }
  const Eigen::Vector3d& lever_arm() const { return lever_arm_; }

  /// C_S^B at platform angle θ.
  Eigen::Matrix3d sensor_to_body(double theta) const;

  /// ω_BS^S: the platform's angular rate as the sensor sees it.
  Eigen::Vector3d platform_rate(const PlatformState& s) const { return s.rate * axis_; }

  /// Specific force the lever arm adds, in B (see the header comment).
  Eigen::Vector3d lever_arm_acceleration(const PlatformState& s, const Eigen::Matrix3d& c_sb,
                                         const Eigen::Vector3d& w_ib, const Eigen::Vector3d& w_ib_dot) const;

 private:
  Eigen::Vector3d axis_;
  Eigen::Vector3d lever_arm_;
};

}  // namespace rimu::sim
