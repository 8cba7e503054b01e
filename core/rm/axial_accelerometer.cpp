#include "core/rm/axial_accelerometer.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

AxialAccelerometer::AxialAccelerometer(const RmOptions& o)
    : o_(o),
      gamma_(site_gravity(o)),
      min_cos_(std::cos(o.axial_acc_max_tilt_deg * deg_to_rad)) {}

void AxialAccelerometer::add(const Eigen::Vector3d& f, double duration) {
  if (!site_known() || !f.allFinite() || !(duration > 0.0)) return;
  const double inplane2 = f.head<2>().squaredNorm();
  const double axial2 = gamma_ * gamma_ - inplane2;
  // f_z = ±γ·cos(tilt): beyond the limit (or |f_xy| > γ: motion) the segment says nothing.
  observable_ = axial2 > 0.0 && std::sqrt(axial2) >= gamma_ * min_cos_;
  if (!observable_) return;
  const double expected = std::copysign(std::sqrt(axial2), f.z());
  fit_.add(f.z() - expected, duration, o_.axial_zupt_window_s);
}

std::optional<double> AxialAccelerometer::update(bool have_estimate) {
  return fit_.take(have_estimate ? o_.axial_acc_max_drift : o_.axial_acc_max_change);
}

}  // namespace rimu
