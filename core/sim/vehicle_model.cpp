#include "core/sim/vehicle_model.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/sim/rotations.hpp"

namespace rimu::sim {
namespace {

RateSchedule make_yaw(const VehicleOptions& o) {
  std::vector<RateSchedule::Change> changes;
  for (const RateChange& c : o.yaw_changes) changes.push_back({c.at_s, c.rate_dps * deg_to_rad});
  return RateSchedule(changes, o.yaw_ramp_s, 0.0);
}

}  // namespace

VehicleModel::VehicleModel(const VehicleOptions& options)
    : initial_attitude_(body_to_level(options.attitude_deg[0] * deg_to_rad, options.attitude_deg[1] * deg_to_rad,
                                      options.attitude_deg[2] * deg_to_rad)),
      gravity_(options.gravity_mps2),
      yaw_(make_yaw(options)) {
  const double lat = options.latitude_deg * deg_to_rad;
  earth_rate_level_ = Eigen::Vector3d(0.0, std::cos(lat), std::sin(lat)) * (options.earth_rate ? earth_rate : 0.0);
}

VehicleState VehicleModel::at(double t) const {
  VehicleState v;
  v.body_to_level = rot_z(yaw_.angle(t)) * initial_attitude_;
  const Eigen::Matrix3d c_lb = v.body_to_level.transpose();
  const Eigen::Vector3d up_b = c_lb.col(2);
  const Eigen::Vector3d w_lb = yaw_.rate(t) * up_b;  // ω_LB^B
  v.rate = c_lb * earth_rate_level_ + w_lb;
  // d/dt (C_L^B w^L) = −ω_LB^B × ω_IB^B + C_L^B dw^L/dt
  v.rate_dot = -w_lb.cross(v.rate) + yaw_.accel(t) * up_b;
  v.specific_force = c_lb * Eigen::Vector3d(0.0, 0.0, gravity_);
  return v;
}

}  // namespace rimu::sim
