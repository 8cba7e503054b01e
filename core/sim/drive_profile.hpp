#pragma once
// Ground-vehicle driving profiles (docs/simulator.md "Driving"): the parameters of each profile
// and the route it generates from the seed — a sequence of segments (accelerate, cruise, turn,
// brake, stop at a light) drawn one at a time from the vehicle's own random stream, so the same
// seed gives the same route. Pure computation.
#include <cstddef>
#include <vector>

#include "core/sim/rng.hpp"
#include "core/sim/sim_options.hpp"

namespace rimu::sim {

/// What a profile means, in SI units (angles in rad). `vehicle.jerk_mps3`, `vibration` and
/// `road` scale or replace the defaults (drive_params).
struct DriveParams {
  double max_accel = 2.5;       ///< [m/s²] largest generated acceleration
  double max_brake = 3.0;       ///< [m/s²] largest generated braking (also a stop's default)
  double jerk = 1.5;            ///< [m/s³] longitudinal jerk limit
  double min_speed = 8.0;       ///< [m/s] generated cruise speeds …
  double max_speed = 20.0;      ///< … up to this
  double max_yaw_rate = 0.26;   ///< [rad/s] generated turns
  double max_lat_accel = 3.0;   ///< [m/s²] v·ψ̇ of a generated turn
  double yaw_accel = 0.17;      ///< [rad/s²] limit of the yaw rate's change
  double turn_speed = 1.0;      ///< [m/s] below this the yaw rate scales with v (no turning on the spot)
  double stop_probability = 0.4;  ///< after cruising: stop at a light
  double stop_min_s = 10.0;     ///< standing time at a light …
  double stop_max_s = 40.0;     ///< … up to this
  double pitch_gain = 0.0105;   ///< [rad/(m/s²)] suspension: pitch = −k·a_long
  double roll_gain = 0.014;     ///< [rad/(m/s²)] suspension: roll = +k·a_lat
  double suspension_hz = 1.2;   ///< natural frequency of the suspension's second-order response
  double suspension_damping = 0.7;
  double road_pitch = 0.0;      ///< [rad] road pitch amplitude (sum of 3 sinusoids, 0.3–2 Hz) at full speed
  double road_roll = 0.0;       ///< [rad] road roll amplitude
  double road_speed = 10.0;     ///< [m/s] road and vibration scale with min(1, v / this)
  double grade = 0.0;           ///< [rad] the road's slope along the way (sum of 3 sinusoids over the distance, 300–3000 m)
  double crossfall = 0.0;       ///< [rad] the road's slope across (sum of 3 sinusoids over the distance, 100–1000 m)
  double vibration_acc = 0.0;   ///< [m/s²] vertical vibration amplitude (x, y: half), 10–30 Hz
  double vibration_rate = 0.0;  ///< [rad/s] angular vibration amplitude per axis, 10–30 Hz
};

/// The profile's parameters with the vehicle's overrides (jerk, road and vibration scales).
DriveParams drive_params(const VehicleOptions& options);

/// The route, one segment at a time: explicit `segments` (then a final stop), or generated
/// from the profile and the seed (endless).
class RouteGenerator {
 public:
  RouteGenerator(const VehicleOptions& options, const DriveParams& params, std::uint64_t seed);

  /// The next segment, given the vehicle's speed [m/s] when it begins.
  DriveSegment next(double speed);

 private:
  enum class Phase { accelerate, cruise, stop };
  DriveSegment generated(double speed);

  std::vector<DriveSegment> explicit_;
  std::size_t index_ = 0;
  DriveParams params_;
  Rng rng_;
  Phase phase_ = Phase::accelerate;
  int cruise_left_ = 0;
};

}  // namespace rimu::sim
