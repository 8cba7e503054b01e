#include "core/sim/platform_geometry.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/sim/rotations.hpp"

namespace rimu::sim {

PlatformGeometry::PlatformGeometry(const PlatformOptions& options)
    : mount_(Eigen::Matrix3d::Identity()),
      lever_arm_(options.lever_arm_m[0], options.lever_arm_m[1], options.lever_arm_m[2]) {
  const double tilt = options.mount_tilt_deg * deg_to_rad;
  const double azimuth = options.mount_tilt_azimuth_deg * deg_to_rad;
  axis_s_ = Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                            std::cos(tilt));
  // n_S × z = sin τ (sin α, −cos α, 0): turning n_S by τ about its direction brings it onto z.
  if (tilt != 0.0) mount_ = axis_angle(Eigen::Vector3d(std::sin(azimuth), -std::cos(azimuth), 0.0), tilt);
}

Eigen::Matrix3d PlatformGeometry::sensor_to_body(double theta) const { return rot_z(theta) * mount_; }

Eigen::Vector3d PlatformGeometry::lever_arm_acceleration(const PlatformState& s, const Eigen::Matrix3d& c_sb,
                                                         const Eigen::Vector3d& w_ib,
                                                         const Eigen::Vector3d& w_ib_dot) const {
  if (lever_arm_.isZero()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d r = c_sb * lever_arm_;
  const Eigen::Vector3d z_r = z.cross(r);
  return w_ib_dot.cross(r) + w_ib.cross(w_ib.cross(r)) + 2.0 * s.rate * w_ib.cross(z_r) + s.accel * z_r +
         s.rate * s.rate * z.cross(z_r);
}

}  // namespace rimu::sim
