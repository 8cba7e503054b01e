#include "core/rm/in_plane_scale.hpp"

#include <cmath>

#include "core/earth_model.hpp"
#include "core/units.hpp"

namespace rimu {

InPlaneScale::InPlaneScale(const RmOptions& o)
    : o_(o),
      gamma_(o.latitude_deg ? earth::normal_gravity(*o.latitude_deg * deg_to_rad, o.height_m) : 0.0),
      max_fz_(gamma_ * std::sin(o.in_plane_scale_max_elevation_deg * deg_to_rad)),
      state_(gamma_ > 0.0 ? GravityFitState::learning : GravityFitState::no_site) {}

bool InPlaneScale::add(const Eigen::Vector3d& f, double duration) {
  if (state_ == GravityFitState::no_site || !f.allFinite() || !(duration > 0.0)) return false;
  const double along2 = gamma_ * gamma_ - f.z() * f.z();
  const double xy = f.head<2>().norm();
  if (!(std::abs(f.z()) <= max_fz_) || !(along2 > 0.0) || !(xy > 0.0)) {
    if (state_ != GravityFitState::estimated) state_ = GravityFitState::unobservable;
    return false;
  }
  // |f_xy| = (1 + s̄)·√(γ² − f_z²): the relative excess is what the estimate still misses.
  fit_.add(xy / std::sqrt(along2) - 1.0, duration, o_.axial_zupt_window_s);
  const bool have = state_ == GravityFitState::estimated;
  const auto change = fit_.take(have ? o_.in_plane_scale_max_drift : o_.in_plane_scale_max_change);
  if (!change) {
    if (!have) state_ = GravityFitState::learning;
    return false;
  }
  // The segments were corrected by 1/(1 + s̄): the new factor multiplies the old.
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
