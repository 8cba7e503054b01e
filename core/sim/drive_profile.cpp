#include "core/sim/drive_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sim/rotations.hpp"

namespace rimu::sim {

DriveParams drive_params(const VehicleOptions& o) {
  DriveParams p;  // the defaults are the `drive` profile's kinematics without road or vibration
  switch (o.profile) {
    case DriveProfile::none:  // explicit segments on a smooth road
      break;
    case DriveProfile::gentle:
      p.max_accel = 1.0;
      p.max_brake = 1.0;
      p.jerk = 0.5;
      p.min_speed = 5.0;
      p.max_speed = 14.0;
      p.max_yaw_rate = 5.0 * deg_to_rad;
      p.max_lat_accel = 1.0;
      p.yaw_accel = 2.0 * deg_to_rad;
      p.stop_probability = 0.2;
      p.stop_min_s = 10.0;
      p.stop_max_s = 30.0;
      p.road_pitch = 0.1 * deg_to_rad;
      p.road_roll = 0.1 * deg_to_rad;
      p.grade = 1.5 * deg_to_rad;
      p.crossfall = 1.0 * deg_to_rad;
      p.vibration_acc = 0.1;
      p.vibration_rate = 0.05 * deg_to_rad;
      break;
    case DriveProfile::drive:
      p.max_yaw_rate = 15.0 * deg_to_rad;
      p.yaw_accel = 10.0 * deg_to_rad;
      p.road_pitch = 0.4 * deg_to_rad;
      p.road_roll = 0.3 * deg_to_rad;
      p.grade = 2.5 * deg_to_rad;
      p.crossfall = 1.5 * deg_to_rad;
      p.vibration_acc = 0.5;
      p.vibration_rate = 0.3 * deg_to_rad;
      break;
    case DriveProfile::rough:
      p.jerk = 2.0;
      p.min_speed = 6.0;
      p.max_speed = 16.0;
      p.max_yaw_rate = 15.0 * deg_to_rad;
      p.yaw_accel = 10.0 * deg_to_rad;
      p.road_pitch = 2.5 * deg_to_rad;
      p.road_roll = 2.0 * deg_to_rad;
      p.road_speed = 6.0;
      p.grade = 4.0 * deg_to_rad;
      p.crossfall = 2.0 * deg_to_rad;
      p.vibration_acc = 3.0;
      p.vibration_rate = 3.0 * deg_to_rad;
      break;
  }
  if (o.jerk_mps3 > 0.0) p.jerk = o.jerk_mps3;
  p.road_pitch *= o.road;
  p.road_roll *= o.road;
  p.grade *= o.terrain;
  p.crossfall *= o.terrain;
  p.vibration_acc *= o.vibration;
  p.vibration_rate *= o.vibration;
  return p;
}

RouteGenerator::RouteGenerator(const VehicleOptions& options, const DriveParams& params, std::uint64_t seed)
    : explicit_(options.segments), params_(params), rng_(seed, RngStream::vehicle_route) {}

DriveSegment RouteGenerator::next(double speed) {
  if (!explicit_.empty()) {
    if (index_ < explicit_.size()) return explicit_[index_++];
    // After the explicit route the vehicle brakes to a stop and stands.
    return DriveSegment{std::numeric_limits<double>::infinity(), -params_.max_brake, 0.0, true};
  }
  return generated(speed);
}

DriveSegment RouteGenerator::generated(double speed) {
  const DriveParams& p = params_;
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * rng_.uniform(); };
  DriveSegment s;
  switch (phase_) {
    case Phase::accelerate: {
      // To a new cruise speed; a jerk-limited ramp up and down costs a/J of time at full a.
      const double target = between(p.min_speed, p.max_speed);
      const double dv = target - speed;
      phase_ = Phase::cruise;
      cruise_left_ = 1 + static_cast<int>(rng_.below(3));
      if (std::abs(dv) < 1.0) return generated(speed);
      const double a = (dv > 0 ? p.max_accel : -p.max_brake) * between(0.5, 1.0);
      s.accel_mps2 = a;
      s.duration_s = dv / a + std::abs(a) / p.jerk;
      return s;
    }
    case Phase::cruise: {
      if (--cruise_left_ <= 0) phase_ = rng_.bernoulli(p.stop_probability) ? Phase::stop : Phase::accelerate;
      if (rng_.bernoulli(0.5) && speed > 2.0 * p.turn_speed) {
        // A turn of 20°…100° at up to the profile's yaw rate and lateral acceleration.
        const double limit = std::min(p.max_yaw_rate, p.max_lat_accel / speed);
        const double rate = limit * between(0.4, 1.0) * (rng_.bernoulli(0.5) ? 1.0 : -1.0);
        const double angle = between(20.0, 100.0) * deg_to_rad;
        s.yaw_rate_dps = rate * rad_to_deg;
        s.duration_s = angle / std::abs(rate) + std::abs(rate) / p.yaw_accel;
      } else {
        s.duration_s = between(5.0, 25.0);
      }
      return s;
    }
    case Phase::stop: {
      // Brake to a stop, let the suspension settle, stand at the light.
      phase_ = Phase::accelerate;
      const double a = p.max_brake * between(0.6, 1.0);
      s.stop = true;
      s.accel_mps2 = -a;
      s.duration_s = speed / a + a / p.jerk + 4.0 + between(p.stop_min_s, p.stop_max_s);
      return s;
    }
  }
  return s;
}

}  // namespace rimu::sim
