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
///   dθ/dt = Ω_seg·r(θ),  r(θ) = 1 + Σ_k (a_k cos kθ + b_k sin kθ)  (k = 1..8).
/// r is fitted to w/Ω (w the axial gyro rate, Ω the revolution's mean rate) over standing
/// revolutions, where the gyro sees the platform alone. Then within a segment of known
/// angle Δ and duration T: G(θ) − G(θ0) = (t − t0)/T·(G(θ0 + Δ) − G(θ0)) with
/// G(θ) = ∫₀^θ dθ'/r(θ') (a table), solved for θ.
///
/// Eight harmonics, not fewer: a ripple with as many cycles per turn as there are magnets
/// (a 4-pole motor, a gear; k = 4, 8 with four magnets) takes the same time over every
/// segment, so the control points never see it and only this fit can. Left out, its θ error
/// is a_k/k (0.5 % at k = 4: 0.07°), a wobble of the output frame at k cycles per turn and
/// of the axial rate by a_k·Ω.
class RippleProfile {
 public:
  static constexpr int kHarmonics = 8;
  static constexpr int kParams = 2 * kHarmonics + 1;
  static constexpr int kTable = 512;
  using Coefficients = Eigen::Matrix<double, kParams, 1>;

  /// Adds a standing segment's samples (θ by the gyro phase; w/Ω).
  void add(double theta, double w_over_omega);
  /// Ends a standing segment; after `min_revs` revolutions of them the profile is built.
  void commit_segment(int magnets);
  /// Forgets the current segment's samples (the segment was not standing).
  void drop_segment();
  bool valid() const { return valid_; }
  /// Whether more standing revolutions are still wanted.
  bool learning() const { return revs_ < kMaxRevs; }
  /// Standing revolutions behind the profile in use (a loaded one: the file's).
  int revolutions() const { return used_revs_; }
  /// θ at time t inside a segment (the model phase), given the segment's G(θ0), G(θ0 + Δ).
  double theta(const PhaseSegment& seg, double t, double g0, double g1) const;
  double g(double theta) const;  ///< G(θ), continued past 2π
  /// G⁻¹(y): the θ with G(θ) = y, any number of turns.
  double theta_of_g(double y) const;
  /// r(θ): the platform's rate at θ relative to its mean (in G: dθ/dG).
  double rate_factor(double theta) const;
  /// Where in time a closure's centre lies: the fraction of its duration at which θ passes
  /// `magnet`, for edges at magnet ∓ `half_width` (signed: negative while θ decreases).
  /// At a constant rate 0.5; with the ripple (G(θ) = Ω·t along the closure)
  /// (G(m) − G(m − h)) / (G(m + h) − G(m − h)), which is 0.5 + r'(m)·h/4 to first order.
  double centre_fraction(double magnet, double half_width) const;
  const Coefficients& coefficients() const { return coef_; }
  /// A saved profile (an installation constant, InstallationCalibration): in use at once,
  /// and standing revolutions refine it only once more of them than `revs` are seen.
  /// False (nothing changes) when the coefficients are no possible ripple.
  bool load(const Coefficients& c, int revs);
  /// The profile in use no longer fits the platform (PlatformAngle's check): learning
  /// starts afresh from the next standing revolutions; the old profile stays in use until
  /// the new one is built.
  void relearn();
  /// The largest |r − 1| a profile may have (a motor whose rate changes by half within a
  /// turn is no rotator this models).
  static constexpr double max_ripple = 0.5;

 private:
  static constexpr int kMinRevs = 4;
  static constexpr int kMaxRevs = 64;
  void build();
  /// Makes c (c(0) = 1) the profile in use: its G and G⁻¹ tables. False: not a possible ripple.
  bool use(const Coefficients& c);
  Eigen::Matrix<double, kParams, kParams> n_ = Eigen::Matrix<double, kParams, kParams>::Zero(), seg_n_ = n_;
  Eigen::Matrix<double, kParams, 1> h_ = Eigen::Matrix<double, kParams, 1>::Zero(), seg_h_ = h_;
  Coefficients coef_ = Coefficients::Zero();
  double segs_ = 0.0;
  int revs_ = 0;       // standing revolutions in the accumulators
  int used_revs_ = 0;  // … behind the profile in use
  int loaded_revs_ = 0;
  bool valid_ = false;
  std::array<double, kTable + 1> table_{};  // G at 2π·i/kTable
  std::array<double, kTable + 1> inv_r_{};  // 1/r at 2π·i/kTable (G's slopes)
  std::array<double, kTable + 1> inv_{};    // θ at G = G(2π)·j/kTable
};

}  // namespace rimu
