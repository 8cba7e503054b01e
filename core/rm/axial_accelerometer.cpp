#include "core/rm/axial_accelerometer.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

AxialAccelerometer::AxialAccelerometer(const RmOptions& o)
    : o_(o),
      gamma_(site_gravity(o)),
      min_cos_(std::cos(o.axial_acc_max_tilt_deg * deg_to_rad)),
      revs_(o.magnets, o.acc_noise_density),
      tilted_(gamma_, o) {}

std::optional<double> AxialAccelerometer::add(const Eigen::Vector3d& f, double duration, bool have_estimate, double t,
                                              double in_plane_scale) {
  if (!site_known() || !f.allFinite() || !(duration > 0.0)) return std::nullopt;
  // f_z = ±γ·cos(tilt): beyond the limit (or |f_xy| > γ: motion) this fit says nothing.
  const double axial2 = gamma_ * gamma_ - f.head<2>().squaredNorm();
  const bool near_vertical = axial2 > 0.0 && std::sqrt(axial2) >= gamma_ * min_cos_;
  if (near_vertical != near_vertical_) revs_.end_standstill();  // the axis crossed the limit
  near_vertical_ = near_vertical;
  if (!near_vertical_) return add_tilted(f, duration, t, in_plane_scale);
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

std::optional<double> AxialAccelerometer::add_tilted(const Eigen::Vector3d& f, double duration, double t,
                                                     double in_plane_scale) {
  if (o_.axial_acc_tilted == TiltedAxialAcc::off || !(f.head<2>().norm() < 2.0 * gamma_)) return std::nullopt;
  Eigen::Vector3d read = f;  // as read: revolutions either side of an update compare
  read.z() += value_;
  read.head<2>() *= 1.0 + in_plane_scale;
  const auto block = revs_.add(read, duration);
  if (!block) return std::nullopt;
  const Eigen::Vector3d m = block->mean();
  if (!tilted_.add(m.z(), m.head<2>().norm(), block->duration, t)) {
    revs_.close();  // motion: this standstill gives no more
    return std::nullopt;
  }
  if (!tilted_.informed()) return std::nullopt;
  if (o_.axial_acc_tilted == TiltedAxialAcc::next_start) {
    held_ = tilted_.axial();  // for the next start: no step in this run's outputs
    return std::nullopt;
  }
  const double change = tilted_.axial() - value_;
  value_ = tilted_.axial();
  return change;
}

}  // namespace rimu
