#pragma once
// The vehicle-dynamics detector: is the vehicle (not the platform) standing or moving?
// Judged per segment (control point to control point) from the compensated signals.
#include <Eigen/Core>
#include <array>
#include <utility>

#include "core/rm/rm_options.hpp"
#include "core/rm/rm_status.hpp"

namespace rimu {

/// What one segment's samples say about the vehicle's motion. Variances are per sample
/// and per axis, from successive differences, Σ(x_i − x_{i−1})²/(2(n−1)): white noise
/// gives its variance, a slow signal (the body frame turning, road pitch, a bias rotating
/// with the platform) almost nothing, vibration a lot — so the rotation itself does not
/// look like motion.
struct SegmentMotion {
  int n = 0;                      ///< samples
  int slot = 0;                   ///< the segment's place in the revolution (its closing magnet)
  double gyr_var = 0.0;           ///< in-plane gyros (body frame), mean of x and y [rad²/s²]
  double acc_var = 0.0;           ///< accelerometers (body frame), mean of x, y, z [m²/s⁴]
  bool has_means = false;         ///< the means below are valid (a bias solution existed)
  bool has_axial = false;         ///< the axial mean rate is valid (axial scale known)
  bool magnets_known = false;     ///< the magnet angles are calibrated: a segment's axial mean is the body's turn
  Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero();  ///< body-frame mean specific force
  Eigen::Vector3d gyr_mean = Eigen::Vector3d::Zero();  ///< body-frame mean rate (z: beyond the platform's turn)
};

/// Accumulates SegmentMotion over a segment's samples (body-frame values).
class SegmentMotionSum {
 public:
  void add(const Eigen::Vector3d& acc_b, const Eigen::Vector3d& gyr_b);
  SegmentMotion result() const;

 private:
  int n_ = 0;
  Eigen::Vector3d prev_acc_ = Eigen::Vector3d::Zero(), prev_gyr_ = Eigen::Vector3d::Zero();
  double d2_acc_ = 0.0, d2_gyr_ = 0.0;
  Eigen::Vector3d sum_acc_ = Eigen::Vector3d::Zero(), sum_gyr_ = Eigen::Vector3d::Zero();
};

/// Standing after `standstill_revs` revolutions of quiet segments; moving at the first
/// segment that is not quiet. A segment is quiet when its vibration is at the sensor's
/// noise (the standing variance: measured while the platform was locked, else from the
/// configured noise densities), its mean in-plane body rate is below `still_rate_rad_s`
/// (the axial one, over a revolution, below 3× that), and its mean rate and specific force
/// stay within `still_rate_rad_s` and `still_force_m_s2` of the standstill's at the same place
/// in the revolution (a segment's mean carries what repeats with θ: magnet angle errors,
/// the sensor's tilt on the platform swinging gravity through z with a horizontal axis).
class VehicleDynamics {
 public:
  explicit VehicleDynamics(const RmOptions& o);

  /// A sample while the platform stands (the standing-noise baseline).
  void add_locked(const Eigen::Vector3d& acc, const Eigen::Vector3d& gyr);
  /// The nominal sample interval (for the configured-noise baseline).
  void set_sample_interval(double dt) { dt_ = dt; }
  /// Judges one segment; true when the state changed.
  bool on_segment(const SegmentMotion& s);
  /// The magnet angles changed (their calibration): a segment's means move with its
  /// magnets' angles (g·δ on a horizontal axis: 0.34° is 5.8 mg, beyond still_force_m_s2), so
  /// the standstill's references per slot start again. The state is kept.
  void magnets_changed();
  /// The specific force's correction changed (an estimate against normal gravity: the
  /// axial accelerometer, the in-plane scale): the standstill's force references become what
  /// the new correction gives, f ← gain ⊙ f + offset. Left as they were, the estimate's own
  /// step (4 mg for a first axial estimate) would read as motion beyond still_force_m_s2.
  void rebase_force(const Eigen::Vector3d& gain, const Eigen::Vector3d& offset);

  VehicleState state() const { return state_; }
  /// Consecutive quiet segments up to the last one.
  int quiet_run() const { return quiet_run_; }
  bool last_quiet() const { return quiet_run_ > 0; }
  /// Strong motion (vibration ≫ noise) in a good share of the recent segments.
  bool rough() const { return rough_; }
  /// The last segment's vibration relative to the standing noise (max of gyro and acc).
  double last_ratio() const { return last_ratio_; }

 private:
  double gyr_noise_var() const;
  double acc_noise_var() const;
  /// The segment's means within the standstill's limits (absolute, and against the same
  /// place in the revolution); advances the axial boxcar.
  bool means_quiet(const SegmentMotion& s, std::size_t slot);
  /// A quiet segment's means into the standstill's reference at its place.
  void learn_reference(const SegmentMotion& s, std::size_t slot);
  /// Motion: the run and every reference start over.
  void restart();

  const RmOptions& o_;
  int segs_for_standing_;
  int segs_per_rev_;
  double dt_ = 0.01;
  // locked baseline (successive differences)
  bool have_prev_ = false;
  Eigen::Vector3d prev_acc_ = Eigen::Vector3d::Zero(), prev_gyr_ = Eigen::Vector3d::Zero();
  double lk_n_ = 0.0, lk_d2_acc_ = 0.0, lk_d2_gyr_ = 0.0;
  // state
  VehicleState state_ = VehicleState::unknown;
  int quiet_run_ = 0;
  static constexpr int kSlots = 16;
  // Eigen vectors are not zeroed by {}: filled in the constructor.
  std::array<Eigen::Vector3d, kSlots> f_ref_;
  std::array<Eigen::Vector3d, kSlots> w_ref_;
  std::array<int, kSlots> f_ref_n_{};
  std::array<int, kSlots> ref_axial_n_{};  ///< axial means in w_ref_ (made with the axial calibration)
  bool ref_axial_ = false;
  // the newest revolution's axial segment means (sum of rate·samples, samples)
  std::array<std::pair<double, int>, kSlots> axial_ring_{};
  double axial_sum_ = 0.0;
  int axial_cnt_ = 0;
  int axial_n_ = 0;
  double strong_avg_ = 0.0;
  bool rough_ = false;
  double last_ratio_ = 0.0;
};

}  // namespace rimu
