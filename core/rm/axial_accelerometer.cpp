#include "core/rm/axial_accelerometer.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

AxialAccelerometer::AxialAccelerometer(const RmOptions& o)
    : o_(o),
      gamma_(site_gravity(o)),
      min_cos_(std::cos(o.axial_acc_max_tilt_deg * deg_to_rad)),
      revs_(o.magnets, o.acc_noise_density) {}

std::optional<double> AxialAccelerometer::add(const Eigen::Vector3d& f, double duration, bool have_estimate) {
  if (!site_known() || !f.allFinite() || !(duration > 0.0)) return std::nullopt;
  // f_z = ±γ·cos(tilt): beyond the limit (or |f_xy| > γ: motion) the segment says nothing.
  const double axial2 = gamma_ * gamma_ - f.head<2>().squaredNorm();
  observable_ = axial2 > 0.0 && std::sqrt(axial2) >= gamma_ * min_cos_;
  if (!observable_) {
    revs_.end_standstill();
    return std::nullopt;
  }
  Eigen::Vector3d read = f;
  read.z() += value_;  // as read: revolutions either side of an update compare
  const auto block = revs_.add(read, duration);
  if (!block) return std::nullopt;
  const Eigen::Vector3d m = block->mean() - Eigen::Vector3d(0.0, 0.0, value_);
  const double axial_sq = gamma_ * gamma_ - m.head<2>().squaredNorm();
  if (!(axial_sq > 0.0)) return std::nullopt;
  fit_.add(m.z() - std::copysign(std::sqrt(axial_sq), m.z()), block->duration, o_.axial_zupt_window_s);
  const int refused = fit_.rejected();
  const auto change = fit_.take(have_estimate ? o_.axial_acc_max_drift : o_.axial_acc_max_change);
  if (fit_.rejected() != refused) revs_.close();
  if (change) value_ += *change;
  return change;
}

}  // namespace rimu
