#include "core/rm/in_plane_scale.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

InPlaneScale::InPlaneScale(const RmOptions& o)
    : o_(o),
      gamma_(site_gravity(o)),
      max_fz_(gamma_ * std::sin(o.in_plane_scale_max_elevation_deg * deg_to_rad)),
      revs_(o.magnets, o.acc_noise_density),
      state_(gamma_ > 0.0 ? GravityFitState::learning : GravityFitState::no_site) {}

bool InPlaneScale::add(const Eigen::Vector3d& f, double duration, double axial_acc) {
  if (state_ == GravityFitState::no_site || !f.allFinite() || !(duration > 0.0)) return false;
  if (!(std::abs(f.z()) <= max_fz_) || !(gamma_ * gamma_ - f.z() * f.z() > 0.0) || !(f.head<2>().norm() > 0.0)) {
    if (state_ != GravityFitState::estimated) state_ = GravityFitState::unobservable;
    end_standstill();
    return false;
  }
  if (state_ == GravityFitState::unobservable) state_ = GravityFitState::learning;
  Eigen::Vector3d read = f;
  read.head<2>() *= 1.0 + scale_;  // as read: revolutions either side of an update compare
  read.z() += axial_acc;           // (of either estimate)
  axial_ = axial_acc;
  const auto block = revs_.add(read, duration);
  return block && take(*block);
}

void InPlaneScale::interrupt() { revs_.interrupt(); }

void InPlaneScale::end_standstill() { revs_.end_standstill(); }

bool InPlaneScale::take(const StandingRevolutions::Block& b) {
  Eigen::Vector3d f = b.mean();
  f.z() -= axial_;  // corrected by the axial accelerometer's estimate now
  // |f_xy| = (1 + s̄)·√(γ² − f_z²): the relative excess beyond the estimate is what it misses.
  const double expected = (1.0 + scale_) * std::sqrt(gamma_ * gamma_ - f.z() * f.z());
  const double residual = f.head<2>().norm() / expected - 1.0;
  const bool have = state_ == GravityFitState::estimated;
  const double limit = have ? o_.in_plane_scale_max_drift : o_.in_plane_scale_max_change;
  // Once estimated, a block that says the scale moved beyond the drift is motion: this
  // standstill gives no more (the window's mean alone would dilute it into the estimate).
  if (have && !(std::abs(residual) <= limit)) {
    ++refused_;
    revs_.close();
    return false;
  }
  fit_.add(residual, b.duration, o_.axial_zupt_window_s);
  const int refused = fit_.rejected();
  const auto change = fit_.take(limit);
  if (fit_.rejected() != refused) revs_.close();
  if (!change) return false;
  // The revolutions were corrected by 1/(1 + s̄): the new factor multiplies the old.
  scale_ = (1.0 + scale_) * (1.0 + *change) - 1.0;
  seconds_ = fit_.seconds();
  state_ = GravityFitState::estimated;
  return true;
}

void InPlaneScale::load(double scale, double seconds) {
  if (state_ == GravityFitState::no_site || !std::isfinite(scale) || !(seconds > 0.0)) return;
  scale_ = scale;
  seconds_ = seconds;
  state_ = GravityFitState::estimated;
}

}  // namespace rimu
