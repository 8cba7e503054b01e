#include "core/eval/error_growth.hpp"

#include <algorithm>
#include <cmath>

namespace rimu::eval {

ErrorGrowth error_growth(const Eigen::Vector3d& dw, const Eigen::Vector3d& da, double T) {
  ErrorGrowth e;
  e.eps = dw * T;
  e.dv = da * T + dw * (g_eq3 * T * T / 2.0);
  e.ds = da * (T * T / 2.0) + dw * (g_eq3 * T * T * T / 6.0);
  return e;
}

NoiseFloor noise_floor(double gyro_noise_density, double acc_noise_density, double T) {
  const double sq = std::sqrt(T);
  NoiseFloor f;
  f.eps = gyro_noise_density * sq;
  f.dv = acc_noise_density * sq + f.eps * g_eq3 * T / 2.0;
  f.ds = acc_noise_density * sq * T / 2.0 + f.eps * g_eq3 * T * T / 6.0;
  return f;
}

void CumulativeIntegral::add(double t, const Eigen::Vector3d& x) {
  if (t_.empty()) {
    t_.push_back(t);
    cum_.push_back(Eigen::Vector3d::Zero());
  } else {
    if (t <= t_.back()) return;  // out of order or duplicate: ignored
    cum_.push_back(cum_.back() + 0.5 * (t - t_.back()) * (x + last_x_));
    t_.push_back(t);
  }
  last_x_ = x;
}

void CumulativeIntegral::add_integrated(double t, const Eigen::Vector3d& integral) {
  if (!t_.empty() && t <= t_.back()) return;
  t_.push_back(t);
  cum_.push_back(integral);
}

Eigen::Vector3d CumulativeIntegral::at(double t) const {
  if (t_.empty()) return Eigen::Vector3d::Zero();
  if (t <= t_.front()) return cum_.front();
  if (t >= t_.back()) return cum_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin());  // t_[i-1] <= t < t_[i]
  const double w = (t - t_[i - 1]) / (t_[i] - t_[i - 1]);
  return cum_[i - 1] + w * (cum_[i] - cum_[i - 1]);
}

}  // namespace rimu::eval
