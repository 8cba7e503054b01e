#include "core/rm/vehicle_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace rimu {

void SegmentMotionSum::add(const Eigen::Vector3d& acc_b, const Eigen::Vector3d& gyr_b) {
  if (n_ > 0) {
    d2_acc_ += (acc_b - prev_acc_).squaredNorm();
    d2_gyr_ += (gyr_b - prev_gyr_).head<2>().squaredNorm();
  }
  prev_acc_ = acc_b;
  prev_gyr_ = gyr_b;
  sum_acc_ += acc_b;
  sum_gyr_ += gyr_b;
  ++n_;
}

SegmentMotion SegmentMotionSum::result() const {
  SegmentMotion m;
  m.n = n_;
  if (n_ >= 2) {
    const double pairs = static_cast<double>(n_ - 1);
    m.acc_var = d2_acc_ / (2.0 * pairs * 3.0);
    m.gyr_var = d2_gyr_ / (2.0 * pairs * 2.0);
  }
  if (n_ > 0) {
    m.acc_mean = sum_acc_ / n_;
    m.gyr_mean = sum_gyr_ / n_;
  }
  return m;
}

VehicleDynamics::VehicleDynamics(const RmOptions& o)
    : o_(o),
      segs_for_standing_(std::max(1, static_cast<int>(std::lround(o.standstill_revs * o.magnets)))),
      segs_per_rev_(std::clamp(o.magnets, 1, kSlots)) {
  f_ref_.fill(Eigen::Vector3d::Zero());
  w_ref_.fill(Eigen::Vector3d::Zero());
}

void VehicleDynamics::add_locked(const Eigen::Vector3d& acc, const Eigen::Vector3d& gyr) {
  if (have_prev_) {
    lk_d2_acc_ += (acc - prev_acc_).squaredNorm();
    lk_d2_gyr_ += (gyr - prev_gyr_).head<2>().squaredNorm();
    lk_n_ += 1.0;
  }
  prev_acc_ = acc;
  prev_gyr_ = gyr;
  have_prev_ = true;
}

namespace {
// The measured standing variance when there is enough of it, kept within a factor 4 of
// the configured one (a vehicle that moved while the platform was locked inflates it).
double baseline(double measured_d2, double pairs, int axes, double configured) {
  if (pairs < 100.0) return configured;
  const double v = measured_d2 / (2.0 * pairs * axes);
  return std::clamp(v, 0.25 * configured, 4.0 * configured);
}
}  // namespace

// White noise of density N averaged over a sample interval dt: variance N²/dt.
double VehicleDynamics::gyr_noise_var() const {
  const double cfg = o_.gyro_noise_density * o_.gyro_noise_density / dt_;
  return baseline(lk_d2_gyr_, lk_n_, 2, cfg);
}
double VehicleDynamics::acc_noise_var() const {
  const double cfg = o_.acc_noise_density * o_.acc_noise_density / dt_;
  return baseline(lk_d2_acc_, lk_n_, 3, cfg);
}

void VehicleDynamics::magnets_changed() {
  f_ref_n_.fill(0);
  ref_axial_n_.fill(0);
}

void VehicleDynamics::rebase_force(const Eigen::Vector3d& gain, const Eigen::Vector3d& offset) {
  for (std::size_t k = 0; k < kSlots; ++k)
    if (f_ref_n_[k] > 0) f_ref_[k] = f_ref_[k].cwiseProduct(gain) + offset;
}

bool VehicleDynamics::on_segment(const SegmentMotion& s) {
  if (s.n < 4) return false;
  const double rg = s.gyr_var / gyr_noise_var(), ra = s.acc_var / acc_noise_var();
  last_ratio_ = std::max(rg, ra);
  // A variance from n successive differences of white noise scatters by ≈ √(3/(axes·n)).
  const double n = static_cast<double>(s.n);
  const double lim_g = 1.3 + o_.vibration_sigmas * std::sqrt(3.0 / (2.0 * n));
  const double lim_a = 1.3 + o_.vibration_sigmas * std::sqrt(3.0 / (3.0 * n));
  bool quiet = rg <= lim_g && ra <= lim_a;
  const std::size_t k = static_cast<std::size_t>(std::clamp(s.slot, 0, kSlots - 1));
  if (s.has_means && !means_quiet(s, k)) quiet = false;
  if (quiet) {
    ++quiet_run_;
    if (s.has_means) learn_reference(s, k);
  } else {
    restart();
  }
  const bool strong = last_ratio_ > o_.rough_ratio;
  strong_avg_ += 0.1 * ((strong ? 1.0 : 0.0) - strong_avg_);
  if (!rough_ && strong_avg_ > 0.3) rough_ = true;
  if (rough_ && strong_avg_ < 0.1) rough_ = false;

  const VehicleState before = state_;
  if (!quiet) state_ = VehicleState::moving;
  else if (quiet_run_ >= segs_for_standing_) state_ = VehicleState::standing;
  return state_ != before;
}

bool VehicleDynamics::means_quiet(const SegmentMotion& s, std::size_t k) {
  bool quiet = true;
  // Absolute: the in-plane body rate of the segment; the axial one over about a
  // revolution (a segment's axial mean carries its magnet's angle error until the
  // magnets are calibrated, a revolution's does not).
  if (s.gyr_mean.head<2>().norm() > o_.still_rate_rad_s) quiet = false;
  // With the magnet angles known a segment's own axial mean is the body's turn about the
  // axis (with the axis along the vehicle's lateral axis: the suspension's pitch), held
  // to the in-plane rates' limit.
  if (s.has_axial && s.magnets_known && std::abs(s.gyr_mean.z()) > o_.still_rate_rad_s) quiet = false;
  if (s.has_axial) {
    // A boxcar over the newest revolution's segments, restarted after motion: a running
    // average would carry a braking's pitch (a turn about a horizontal axis along the
    // vehicle's lateral axis) into the standstill for another revolution or two.
    const std::size_t j = static_cast<std::size_t>(axial_n_ % segs_per_rev_);
    axial_sum_ += s.gyr_mean.z() * s.n - axial_ring_[j].first;
    axial_cnt_ += s.n - axial_ring_[j].second;
    axial_ring_[j] = {s.gyr_mean.z() * s.n, s.n};
    ++axial_n_;
    if (axial_n_ >= segs_per_rev_ && std::abs(axial_sum_ / axial_cnt_) > 3.0 * o_.still_rate_rad_s) quiet = false;
  }
  // Relative: against the standstill at the same place in the revolution (what repeats
  // with θ — magnet errors, the tilt swinging gravity through z — is in both).
  // The axial reference holds only means made with the axial calibration: the scale
  // error it removes (0.1 % of 150 °/s = 0.15 °/s) would otherwise read as a turn.
  if (s.has_axial != ref_axial_) {
    for (Eigen::Vector3d& w : w_ref_) w.z() = 0.0;
    ref_axial_ = s.has_axial;
    ref_axial_n_.fill(0);
  }
  if (f_ref_n_[k] > 0) {
    if ((s.acc_mean - f_ref_[k]).norm() > o_.still_force_m_s2) quiet = false;
    Eigen::Vector3d dw = s.gyr_mean - w_ref_[k];
    if (!s.has_axial || ref_axial_n_[k] == 0) dw.z() = 0.0;
    if (dw.norm() > o_.still_rate_rad_s) quiet = false;
  }
  return quiet;
}

void VehicleDynamics::learn_reference(const SegmentMotion& s, std::size_t k) {
  // A running mean over the last 16; the first mean after a reset is taken as it is
  // (what the slot held before is another standstill's, or was never set).
  ++f_ref_n_[k];
  if (f_ref_n_[k] == 1) {
    f_ref_[k] = s.acc_mean;
    w_ref_[k].head<2>() = s.gyr_mean.head<2>();
  } else {
    const double w = 1.0 / std::min(f_ref_n_[k], 16);
    f_ref_[k] += w * (s.acc_mean - f_ref_[k]);
    w_ref_[k].head<2>() += w * (s.gyr_mean.head<2>() - w_ref_[k].head<2>());
  }
  if (s.has_axial) {
    ++ref_axial_n_[k];
    if (ref_axial_n_[k] == 1)
      w_ref_[k].z() = s.gyr_mean.z();
    else
      w_ref_[k].z() += (s.gyr_mean.z() - w_ref_[k].z()) / std::min(ref_axial_n_[k], 16);
  }
}

void VehicleDynamics::restart() {
  quiet_run_ = 0;
  f_ref_n_.fill(0);
  ref_axial_n_.fill(0);
  axial_n_ = 0;
  axial_sum_ = 0.0;
  axial_cnt_ = 0;
  axial_ring_.fill({0.0, 0});
}

}  // namespace rimu
