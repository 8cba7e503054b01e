#pragma once
// The vehicle and the platform's place on it: the body frame B (the platform frame, z the
// rotation axis) w.r.t. local level L (ENU: x east, y north, z up), and what an ideal IMU at B's
// origin measures:
//   ω_IB^B = C_L^B ω_ie^L + ω_LB^B,   ω_ie^L = Ω (0, cos φ, sin φ)
//   f^B    = C_L^B (a^L + (0, 0, g))  (g includes the Earth's centripetal part)
// C_B^L = C_V^L·C_B^V: the vehicle frame V (x forward, y left, z up) and the `mounting` C_B^V.
// - profile none, no segments: a fixed place, C_V^L = Rz(ψ(t))·attitude, ψ̇ the yaw-rate profile
//   `yaw_changes` (turning about the local vertical through B's origin), a^L = 0;
// - driving: ground_vehicle (route, suspension, road, vibration), ω_LB^B = C_V^B ω_LV^V.
// The transport rate (v/R ≈ 3e-6 rad/s at 20 m/s) and the Coriolis acceleration of moving over
// the Earth are left out: L stays at the start's place.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "core/sim/ground_vehicle.hpp"
#include "core/sim/rate_schedule.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

struct VehicleState {
  Eigen::Matrix3d body_to_level = Eigen::Matrix3d::Identity();  ///< C_B^L
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();        ///< ω_IB^B [rad/s]
  Eigen::Vector3d rate_dot = Eigen::Vector3d::Zero();    ///< dω_IB^B/dt [rad/s²]
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();  ///< f^B [m/s²]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    ///< v^L of B's origin [m/s]
  double speed = 0.0;     ///< along the heading [m/s]
  double accel = 0.0;     ///< d(speed)/dt [m/s²]
  double jerk = 0.0;      ///< d²(speed)/dt² [m/s³]
  bool standing = true;   ///< no motion w.r.t. L: speed 0, no rotation besides the Earth's
};

/// C_B^V of a mounting (exact: no rounding of cos 90°).
Eigen::Matrix3d mounting_matrix(Mounting m);

class VehicleModel {
 public:
  /// `drive_start_s`: when a driving vehicle starts (platform.locked_s + ramp_s +
  /// vehicle.standstill_s); `seed`: the route's, road's and vibration's streams.
  explicit VehicleModel(const VehicleOptions& options, double drive_start_s = 0.0, std::uint64_t seed = 1);
  VehicleModel(const VehicleModel& other);
  VehicleModel& operator=(const VehicleModel& other);
  ~VehicleModel();

  /// The state at t. Not thread-safe: a driving vehicle integrates forward and caches.
  VehicleState at(double t) const;
  bool drives() const { return ground_ != nullptr; }

 private:
  Eigen::Vector3d driving_rate(const DriveState& d) const;

  VehicleOptions options_;
  double drive_start_s_;
  std::uint64_t seed_;
  Eigen::Matrix3d mount_;             ///< C_B^V
  Eigen::Matrix3d initial_attitude_;  ///< C_B^L at t = 0 (profile none)
  Eigen::Vector3d earth_rate_level_;  ///< ω_ie^L
  double gravity_;
  RateSchedule yaw_;
  mutable std::unique_ptr<GroundVehicle> ground_;
};

}  // namespace rimu::sim
