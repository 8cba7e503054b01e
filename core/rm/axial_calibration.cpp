#include "core/rm/axial_calibration.hpp"

#include <cmath>
#include <numbers>

namespace rimu {

AxialCalibration::AxialCalibration(const RmOptions& o)
    : o_(o), block_s_(o.axial_bias_window_s / 32.0) {}

void AxialCalibration::add_locked(double t, const Eigen::Vector3d& acc, double wz) {
  if (frozen_ || !o_.axial_calibration) return;
  if (b_size_ == 0 || t - blocks_[(b_head_ + b_size_ - 1) % kBlocks].t0 >= block_s_) {
    if (b_size_ == kBlocks) {
      b_head_ = (b_head_ + 1) % kBlocks;
      --b_size_;
    }
    blocks_[(b_head_ + b_size_) % kBlocks] = Block{t, t, 0.0, 0.0, Eigen::Vector3d::Zero()};
    ++b_size_;
  }
  Block& b = blocks_[(b_head_ + b_size_ - 1) % kBlocks];
  b.t1 = t;
  b.n += 1.0;
  b.sum_wz += wz;
  b.sum_acc += acc;
}

double AxialCalibration::locked_mean() const {
  if (frozen_) return bias_valid_ ? bias_ + earth_z_ : 0.0;
  double n = 0.0, s = 0.0;
  for (std::size_t i = 0; i < b_size_; ++i) {
    n += blocks_[(b_head_ + i) % kBlocks].n;
    s += blocks_[(b_head_ + i) % kBlocks].sum_wz;
  }
  return n > 0.0 ? s / n : 0.0;
}

bool AxialCalibration::freeze_bias(double t) {
  if (frozen_) return bias_valid_;
  frozen_ = true;
  if (!o_.axial_calibration) {
    done_ = true;
    return false;
  }
  // Drop the two newest blocks: the spin-up ramp may have begun below the threshold.
  for (int k = 0; k < 2 && b_size_ > 0; ++k) --b_size_;
  // Keep at most the window.
  double n = 0.0, s = 0.0, t_first = t;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double t_last = 0.0;
  for (std::size_t i = b_size_; i-- > 0;) {
    const Block& b = blocks_[(b_head_ + i) % kBlocks];
    if (n > 0.0 && t_last - b.t0 > o_.axial_bias_window_s) break;
    if (n == 0.0) t_last = b.t1;
    n += b.n;
    s += b.sum_wz;
    acc += b.sum_acc;
    t_first = b.t0;
  }
  locked_s_ = n > 0.0 ? t_last - t_first : 0.0;
  if (n < 2.0 || locked_s_ < o_.axial_bias_min_s) {
    done_ = true;
    return false;
  }
  const double mean = s / n;
  acc /= n;
  const double g = acc.norm();
  vertical_ = g > 0.0 &&
              std::abs(acc.z()) >= g * std::cos(o_.vertical_tolerance_deg * std::numbers::pi / 180.0);
  earth_z_ = 0.0;
  if (vertical_ && o_.latitude_deg) {
    // f = −gravity: f_z > 0 when z points up; the Earth's rate along up is ω_ie·sin(lat).
    earth_z_ = (acc.z() > 0 ? 1.0 : -1.0) * kEarthRate * std::sin(*o_.latitude_deg * std::numbers::pi / 180.0);
    earth_kept_ = true;
  }
  bias_ = mean - earth_z_;
  bias_valid_ = true;
  return true;
}

bool AxialCalibration::on_control_point(std::int64_t p, int magnets, double t, double a,
                                        bool segment_ok) {
  if (!bias_valid_ || scale_valid_ || done_) return false;
  if (!segment_ok || !s_open_) {
    s_open_ = true;
    s_p0_ = p;
    s_t0_ = t;
    s_a0_ = a;
    return false;
  }
  const std::int64_t d = p - s_p0_;
  const std::int64_t need = static_cast<std::int64_t>(o_.axial_scale_revs) * magnets;
  if (d != need && d != -need) return false;
  // a integrates ω_z − bias; the Earth's part left in it is constant: remove it too.
  const double g = (a - s_a0_) - earth_z_ * (t - s_t0_);
  const double truth = 2.0 * std::numbers::pi * static_cast<double>(d) / magnets;
  scale_ = g / truth - 1.0;  // Eq. of METHOD item 7: gyro angle per revolution vs 2π
  scale_valid_ = true;
  done_ = true;
  return true;
}

}  // namespace rimu
