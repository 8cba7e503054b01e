#pragma once
// The vehicle (body frame B) at a fixed place on the Earth: a configured attitude w.r.t. local
// level (ENU: x east, y north, z up), optionally turning about the local vertical with a yaw-rate
// profile (about its own origin, where the platform's axis is). What an ideal IMU at B's origin
// measures:
//   ω_IB^B = C_L^B (ω_ie^L + ψ̇·e_up),   ω_ie^L = Ω (0, cos φ, sin φ)
//   f^B    = C_L^B (0, 0, g)            (g includes the Earth's centripetal part)
#include <Eigen/Core>

#include "core/sim/rate_schedule.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

struct VehicleState {
  Eigen::Matrix3d body_to_level = Eigen::Matrix3d::Identity();  ///< C_B^L
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();        ///< ω_IB^B [rad/s]
  Eigen::Vector3d rate_dot = Eigen::Vector3d::Zero();    ///< dω_IB^B/dt [rad/s²]
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();  ///< f^B [m/s²]
};

class VehicleModel {
 public:
  explicit VehicleModel(const VehicleOptions& options);
  VehicleState at(double t) const;

 private:
  Eigen::Matrix3d initial_attitude_;  ///< C_B^L at t = 0
  Eigen::Vector3d earth_rate_level_;  ///< ω_ie^L
  double gravity_;
  RateSchedule yaw_;
};

}  // namespace rimu::sim
