#include "core/rm/axis_azimuth.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace rimu {

AxisAzimuth::AxisAzimuth(double latitude_rad, double azimuth0_rad) : lat_(latitude_rad), az0_(azimuth0_rad) {}

void AxisAzimuth::add(const Eigen::Vector3d& dth, double dt, bool body_frame, bool moving) {
  if (lost_ || !dth.allFinite() || !std::isfinite(dt)) return;
  if (!body_frame) {
    if (moving) lost_ = true;
    return;
  }
  if (!have_up_) {
    pending_ += dth;
    pending_s_ += dt;
    return;
  }
  dpsi_ += up_.dot(dth) - rimu::earth_rate * std::sin(lat_) * dt;
}

void AxisAzimuth::set_vertical(const Eigen::Vector3d& f) {
  const double g = f.norm();
  if (!(g > 0.0) || !f.allFinite()) return;
  up_ = f / g;  // at rest the specific force points up
  sin_el_ = std::clamp(up_.z(), -1.0, 1.0);
  if (!have_up_) {
    have_up_ = true;
    dpsi_ += up_.dot(pending_) - rimu::earth_rate * std::sin(lat_) * pending_s_;
    pending_.setZero();
    pending_s_ = 0.0;
  }
}

double AxisAzimuth::earth_rate() const {
  const double cos_el = std::sqrt(1.0 - sin_el_ * sin_el_);
  return rimu::earth_rate * (std::sin(lat_) * sin_el_ + std::cos(lat_) * cos_el * std::cos(azimuth()));
}

}  // namespace rimu
