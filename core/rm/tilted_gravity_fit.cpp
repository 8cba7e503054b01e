#include "core/rm/tilted_gravity_fit.hpp"

#include <cmath>

namespace rimu {

TiltedGravityFit::TiltedGravityFit(double gamma, const RmOptions& o)
    : gamma_(gamma),
      noise_density_(o.acc_noise_density),
      prior_e_(o.acc_bias_spread),
      walk_q_(o.acc_bias_instability * o.acc_bias_instability / walk_tau_s) {
  reset_covariance();
}

void TiltedGravityFit::reset_covariance() {
  p_.setZero();
  p_(0, 0) = prior_e_ * prior_e_;
  p_(1, 1) = scale_spread * scale_spread;
}

void TiltedGravityFit::load(double e) {
  if (!std::isfinite(e)) return;
  x_(0) = e;
  reset_covariance();
}

double TiltedGravityFit::axial_sigma() const { return std::sqrt(p_(0, 0)); }

double TiltedGravityFit::equivalent_seconds() const {
  return noise_density_ * noise_density_ / std::max(p_(0, 0), 1e-30);
}

bool TiltedGravityFit::add(double f_z, double h, double duration, double t) {
  if (!(gamma_ > 0.0) || !std::isfinite(f_z) || !std::isfinite(h) || !(duration > 0.0)) return false;
  // The bias walks from the last block taken to this one.
  Eigen::Matrix2d p = p_;
  if (seconds_ > 0.0 && t > t_) p(0, 0) += walk_q_ * (t - t_);
  // The measurement |(f_z − e, h/(1 + s))| = γ, linearised at the estimate.
  const double z = f_z - x_(0);
  const double k = 1.0 + x_(1);
  const double hs = h / k;
  const double norm = std::hypot(z, hs);
  if (!(norm > 0.0)) return false;
  const double rho = norm - gamma_;
  const Eigen::RowVector2d H(-z / norm, -hs * hs / (k * norm));
  const double r = noise_density_ * noise_density_ / duration + floor_mps2 * floor_mps2;
  const double s = (H * p * H.transpose())(0, 0) + r;
  if (!(rho * rho <= gate_sigma * gate_sigma * s)) {
    ++refused_;
    return false;
  }
  // Innovation 0 − ρ: the measurement says |f| − γ = 0.
  const Eigen::Vector2d gain = p * H.transpose() / s;
  x_ += gain * (-rho);
  // Joseph form: the covariance stays symmetric and positive.
  const Eigen::Matrix2d a = Eigen::Matrix2d::Identity() - gain * H;
  p_ = a * p * a.transpose() + gain * r * gain.transpose();
  t_ = std::max(t_, t);
  seconds_ += duration;
  return true;
}

}  // namespace rimu
