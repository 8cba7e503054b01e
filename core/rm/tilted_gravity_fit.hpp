#pragma once
// The axial accelerometer's error on an axis far from the vertical, from standstills at
// different tilts (issue 19 item 4, "horizontal axis: say what is observable, and do that").
#include <Eigen/Core>

#include "core/rm/rm_options.hpp"

namespace rimu {

/**
 * @brief A Kalman filter over the axial accelerometer's error e and the in-plane
 * accelerometers' common scale s, from standing blocks against normal gravity γ.
 *
 * Standing, |f| = γ: (f_z − e)² + (h/(1 + s))² = γ², with f_z the axial reading and h the
 * in-plane magnitude, both as read (the in-plane means RM-corrected: their biases are
 * modulated away, their common scale is not). At one tilt α (the axis's elevation) this is
 * one equation in e and s: ∂|f|/∂e = −sin α, ∂|f|/∂s ≈ −γ cos²α, so on a horizontal axis s
 * takes nearly all of it and e is unobservable. Standstills at tilts that differ separate them
 * (a road's grade along a longitudinal axis, its crossfall across a lateral one): with s free,
 * e's lever is the spread of sin α over the standstills, σ_e ≈ σ_h / spread (0.04 mg blocks
 * 3° apart: ≈ 0.7 mg a pair).
 *
 * State x = (e, s), prior e ~ N(e₀, acc_bias_spread²), s ~ N(0, scale_spread²); e walks with
 * the accelerometer's bias instability (q = instability²/τ_walk per second), s stands. Each
 * block is one measurement, linearised at the estimate: ρ = |(f_z − ê, h/(1 + ŝ))| − γ,
 * H = −((f_z − ê), h²/(1 + ŝ)²)/|…|, R = N²/T + floor². A block whose innovation lies beyond
 * 6σ is motion the detector missed and is refused (the caller closes the standstill).
 * The filter holds what the blocks tell; whether e is known enough to apply is the caller's
 * question (`informed`).
 */
class TiltedGravityFit {
 public:
  static constexpr double scale_spread = 5e-3;  ///< prior 1σ of s (0.5 %)
  static constexpr double walk_tau_s = 60.0;    ///< e walks by the instability per this
  static constexpr double floor_mps2 = 1e-4;    ///< [m/s²] a block's error beyond white noise (0.01 mg)
  static constexpr double gate_sigma = 6.0;

  TiltedGravityFit(double gamma, const RmOptions& o);

  /// One standing block at time t [s]: the axial reading f_z and the in-plane magnitude h as
  /// read [m/s²], over `duration` [s]. False when refused (innovation beyond the gate).
  bool add(double f_z, double h, double duration, double t);
  /// Start from a saved e (calibration.json), with the prior's spread around it.
  void load(double e);

  double axial() const { return x_(0); }
  double axial_sigma() const;
  double prior_sigma() const { return prior_e_; }
  /// e is known to at most half the prior's spread: the standstills' tilts told it.
  bool informed() const { return axial_sigma() <= 0.5 * prior_e_; }
  /// What the estimate is worth in seconds of white noise on the axis: N²/σ_e².
  double equivalent_seconds() const;
  /// The standing seconds the blocks taken span.
  double seconds() const { return seconds_; }
  int refused() const { return refused_; }

 private:
  void reset_covariance();

  double gamma_;
  double noise_density_;
  double prior_e_;
  double walk_q_;  ///< [(m/s²)²/s]
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Zero();
  double t_ = 0.0;         ///< the last block taken (once seconds_ > 0)
  double seconds_ = 0.0;
  int refused_ = 0;
};

}  // namespace rimu
