#pragma once
// Start-up axial gyro bias and scale (METHOD.md item 7).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "core/rm/rm_options.hpp"

namespace rimu {

/// While the platform is locked before its first turn, the mean of ω_z over the last
/// `axial_bias_window_s` → bias. Over the first `axial_scale_revs` whole revolutions
/// (from a control point back to the same magnet) the gyro angle vs N·2π → scale error.
/// Both are frozen once found and applied as ω_z' = (ω_z − bias) / (1 + scale).
///
/// Earth's rate: the locked mean holds bias + the Earth's rate along z. When the latitude
/// is known and the axis is vertical (the locked mean specific force lies within
/// `vertical_tolerance_deg` of ±z), the Earth's part ±ω_ie·sin(lat) (sign of f_z: + when
/// z points up) is left out of the bias, so the output keeps it. Otherwise the bias
/// absorbs it. The scale uses the full locked mean (bias and Earth's rate): both are
/// constant and would otherwise bias the revolution angle.
class AxialCalibration {
 public:
  static constexpr double kEarthRate = 7.2921150e-5;  ///< [rad/s]
  explicit AxialCalibration(const RmOptions& o);

  /// A locked sample (platform not turning).
  void add_locked(double t, const Eigen::Vector3d& acc, double wz);
  /// The platform starts turning at t: drop the last blocks (the ramp may already be in
  /// them) and freeze the bias if enough locked time remains. True if the bias is valid.
  bool freeze_bias(double t);
  /// The locked mean so far (motion detection reference), 0 before any sample.
  double locked_mean() const;

  /// A control point at absolute magnet position p, time t, cumulative angle a of
  /// (ω_z − bias). segment_ok false restarts the scale revolutions. True when the scale
  /// was just found.
  bool on_control_point(std::int64_t p, int magnets, double t, double a, bool segment_ok);

  bool bias_valid() const { return bias_valid_; }
  bool scale_valid() const { return scale_valid_; }
  bool done() const { return done_; }  ///< nothing more will change
  double bias() const { return bias_valid_ ? bias_ : 0.0; }
  double scale() const { return scale_valid_ ? scale_ : 0.0; }
  bool vertical() const { return vertical_; }
  bool earth_kept() const { return earth_kept_; }
  double locked_seconds() const { return locked_s_; }
  double correct(double wz) const { return (wz - bias()) / (1.0 + scale()); }

 private:
  struct Block {
    double t0 = 0.0, t1 = 0.0;
    double n = 0.0, sum_wz = 0.0;
    Eigen::Vector3d sum_acc = Eigen::Vector3d::Zero();
  };
  const RmOptions& o_;
  double block_s_;
  static constexpr std::size_t kBlocks = 40;  // 32 blocks span the window, plus spares
  std::array<Block, kBlocks> blocks_{};
  std::size_t b_head_ = 0, b_size_ = 0;
  bool frozen_ = false;  // bias decided (valid or not)
  bool bias_valid_ = false, scale_valid_ = false, done_ = false;
  double bias_ = 0.0, scale_ = 0.0, earth_z_ = 0.0, locked_s_ = 0.0;
  bool vertical_ = false, earth_kept_ = false;
  // scale revolutions
  bool s_open_ = false;
  std::int64_t s_p0_ = 0;
  double s_t0_ = 0.0, s_a0_ = 0.0;
};

}  // namespace rimu
