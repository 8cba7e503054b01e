#pragma once
// The platform's rate ripple as a function of its angle, learned while the vehicle stands,
// for the phase between control points while the vehicle moves.
#include <Eigen/Core>
#include <array>

#include "core/rm/phase_model.hpp"

namespace rimu {

/// Why: between control points the phase comes from the axial gyro (METHOD.md item 2), which
/// measures the platform's rate *plus the body's rate about the axis*. While the vehicle
/// moves the body turns about the axis too (yaw with a vertical axis; road pitch or roll at
/// 0.3–2 Hz with a horizontal one), and the gyro phase then holds the body's wobble within
/// each segment: a degree of road pitch turns g·1° into the in-plane specific force and the
/// vehicle's yaw rate into the other in-plane gyro. The motor, though, holds the platform's
/// rate *relative to the body*: a mean rate per segment times a ripple that repeats with θ,
///   dθ/dt = Ω_seg·r(θ),  r(θ) = 1 + Σ_k (a_k cos kθ + b_k sin kθ)  (k = 1..3).
/// r is fitted to w/Ω (w the axial gyro rate, Ω the revolution's mean rate) over standing
/// revolutions, where the gyro sees the platform alone. Then within a segment of known
/// angle Δ and duration T: G(θ) − G(θ0) = (t − t0)/T·(G(θ0 + Δ) − G(θ0)) with
/// G(θ) = ∫₀^θ dθ'/r(θ') (a table), solved for θ.
class RippleProfile {
 public:
  static constexpr int kHarmonics = 3;
  static constexpr int kParams = 2 * kHarmonics + 1;
  static constexpr int kTable = 512;

  /// Adds a standing segment's samples (θ by the gyro phase; w/Ω).
  void add(double theta, double w_over_omega);
  /// Ends a standing segment; after `min_revs` revolutions of them the profile is built.
  void commit_segment(int magnets);
  /// Forgets the current segment's samples (the segment was not standing).
  void drop_segment();
  bool valid() const { return valid_; }
  /// Whether more standing revolutions are still wanted.
  bool learning() const { return revs_ < kMaxRevs; }
  /// θ at time t inside a segment (the model phase), given the segment's G(θ0), G(θ0 + Δ).
  double theta(const PhaseSegment& seg, double t, double g0, double g1) const;
  double g(double theta) const;  ///< G(θ), continued past 2π
  const Eigen::Matrix<double, kParams, 1>& coefficients() const { return coef_; }

 private:
  static constexpr int kMinRevs = 8;
  static constexpr int kMaxRevs = 64;
  void build();
  Eigen::Matrix<double, kParams, kParams> n_ = Eigen::Matrix<double, kParams, kParams>::Zero(), seg_n_ = n_;
  Eigen::Matrix<double, kParams, 1> h_ = Eigen::Matrix<double, kParams, 1>::Zero(), seg_h_ = h_;
  Eigen::Matrix<double, kParams, 1> coef_ = Eigen::Matrix<double, kParams, 1>::Zero();
  double segs_ = 0.0;
  int revs_ = 0;
  bool valid_ = false;
  std::array<double, kTable + 1> table_{};  // G at 2π·i/kTable
};

}  // namespace rimu
