#include "core/rm/in_plane_scale.hpp"

#include <cmath>

#include "core/units.hpp"

namespace rimu {

InPlaneScale::InPlaneScale(const RmOptions& o)
    : o_(o),
      gamma_(site_gravity(o)),
      max_fz_(gamma_ * std::sin(o.in_plane_scale_max_elevation_deg * deg_to_rad)),
      state_(gamma_ > 0.0 ? GravityFitState::learning : GravityFitState::no_site) {}

bool InPlaneScale::add(const Eigen::Vector3d& f, double duration) {
  if (state_ == GravityFitState::no_site || !f.allFinite() || !(duration > 0.0)) return false;
  if (!(std::abs(f.z()) <= max_fz_) || !(gamma_ * gamma_ - f.z() * f.z() > 0.0) || !(f.head<2>().norm() > 0.0)) {
    if (state_ != GravityFitState::estimated) state_ = GravityFitState::unobservable;
    end_standstill();
    return false;
  }
  if (state_ == GravityFitState::unobservable) state_ = GravityFitState::learning;
  Eigen::Vector3d read = f;
  read.head<2>() *= 1.0 + scale_;  // as read: revolutions either side of an update compare
  now_.integral += read * duration;
  now_.duration += duration;
  if (++now_.segments < o_.magnets) return false;
  const Revolution done = now_;
  now_ = Revolution{};
  if (closed_) return false;
  if (reference_ && !agree(*reference_, done)) {
    ++disagreed_;
    closed_ = true;
    return false;
  }
  if (!previous_ || !agree(*previous_, done)) {
    if (previous_) ++disagreed_;
    previous_ = done;
    previous_used_ = false;
    return false;
  }
  if (!reference_) reference_ = *previous_;
  if (!previous_used_) pending_.add(*previous_);
  pending_.add(done);
  previous_ = done;
  previous_used_ = true;
  // The standstill's first `hold_s` go in together, once it has lasted that long.
  if (pending_.duration < hold_s) return false;
  const Revolution block = pending_;
  pending_ = Revolution{};
  return take(block);
}

void InPlaneScale::interrupt() {
  now_ = Revolution{};
  previous_.reset();
  previous_used_ = false;
}

void InPlaneScale::end_standstill() {
  interrupt();
  reference_.reset();
  pending_ = Revolution{};
  closed_ = false;
}

bool InPlaneScale::agree(const Revolution& a, const Revolution& b) const {
  const double tolerance = 6.0 * o_.acc_noise_density * std::sqrt(1.0 / a.duration + 1.0 / b.duration);
  return ((a.mean() - b.mean()).cwiseAbs().array() <= tolerance).all();
}

bool InPlaneScale::take(const Revolution& r) {
  const Eigen::Vector3d f = r.mean();
  // |f_xy| = (1 + s̄)·√(γ² − f_z²): the relative excess beyond the estimate is what it misses.
  const double expected = (1.0 + scale_) * std::sqrt(gamma_ * gamma_ - f.z() * f.z());
  const double residual = f.head<2>().norm() / expected - 1.0;
  const bool have = state_ == GravityFitState::estimated;
  const double limit = have ? o_.in_plane_scale_max_drift : o_.in_plane_scale_max_change;
  // Once estimated, a block that says the scale moved beyond the drift is motion: this
  // standstill gives no more (the window's mean alone would dilute it into the estimate).
  if (have && !(std::abs(residual) <= limit)) {
    ++disagreed_;
    closed_ = true;
    return false;
  }
  fit_.add(residual, r.duration, o_.axial_zupt_window_s);
  const int refused = fit_.rejected();
  const auto change = fit_.take(limit);
  if (fit_.rejected() != refused) closed_ = true;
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
