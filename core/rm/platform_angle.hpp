#pragma once
// The platform's angle relative to the vehicle at every sample, from the control points and
// the platform's own rate profile: not from the gyro (METHOD.md "What a navigation filter
// needs from the output").
#include <array>
#include <cstddef>

namespace rimu {

class RippleProfile;

/// Why not the gyro: between control points the axial gyro measures the platform's rate
/// plus the vehicle's turn about the axis, and the two cannot be told apart from it. The
/// motor holds the platform's rate relative to the vehicle: a mean rate that changes slowly
/// times a ripple that repeats with θ (RippleProfile r(θ)). In G(θ) = ∫dθ/r(θ) the platform
/// then advances uniformly in time:
///
///   G(θ̂(t)) = G(α_k) + Ω̂·(t − t_k),   dθ̂/dt = Ω̂·r(θ̂),
///
/// α_k the known angle of the last control point (its magnet) at t_k, and Ω̂ the G-rate of
/// the last revolution's closed segments, Σ(G(α₀ + Δ) − G(α₀)) / ΣT (without a learned
/// profile G(θ) = θ: a constant rate). The vehicle's turns do not enter it. A revolution,
/// not the last segment: a closure's timing noise σ then costs e ≈ 1.06σ instead of 1.7σ.
/// While the rotator changes speed (the revolution's rate moved by more than `steady_rate` at
/// a control point: the spin-up, a speed change) the newest segment's G-rate alone, which
/// lags half a segment behind instead of half a turn.
///
/// At the next control point the prediction errs by e = θ̂(t_{k+1}) − α_{k+1} (the rate
/// changed, the profile is imperfect, the closure's time is noisy). θ̂ does not jump
/// there: e fades out linearly over the first half of the next segment,
///   θ̂(t) = [G⁻¹(G(α_{k+1}) + Ω̂·(t − t_{k+1}))] + e·max(0, 1 − (t − t_{k+1})/τ),
/// so θ̂ stays continuous and its rate, which the axial output subtracts, integrates to the
/// platform's true turn between any two control points: the vehicle's heading from the
/// outputs does not drift by the prediction errors, it is off by at most one e.
///
/// The same e is the model's check: its RMS over the last revolution (`misfit_rad`) is a
/// thousandth of a degree while profile and rate hold and the closures are clean (rimu-sim),
/// a few tenths with bouncing reed contacts (their centres' noise), and degrees when the
/// rotator changes speed (150 → 120 °/s over 2 s) or the profile is another platform's.
class PlatformAngle {
 public:
  /// `magnets`: the segments of one revolution (the rate is their mean).
  explicit PlatformAngle(int magnets);

  /// A control point at t with known angle `alpha` (the magnet's), `delta` the known signed
  /// turn since the previous control point; `closed`: the segment since then is usable (its
  /// duration times the platform's turn). `theta_before`: θ̂(t) as the outputs took it,
  /// from before the profile may have changed at this control point (NaN: none).
  void on_control_point(double t, double alpha, double delta, bool closed, double theta_before,
                        const RippleProfile& profile);
  void invalidate();
  /// θ̂ and its rate can be given (anchored, and a closed segment gave the rate).
  bool valid() const { return valid_; }

  struct Value {
    double theta = 0.0;  ///< θ̂ [rad]
    double rate = 0.0;   ///< dθ̂/dt [rad/s]
  };
  /// θ̂(t) and its rate for t after the last control point (`profile` the one anchored with).
  Value at(double t, const RippleProfile& profile) const;

  /// The platform's mean rate over the last revolution's closed segments: Σ Δ / Σ T [rad/s]
  /// (0 until a whole revolution of them).
  double revolution_rate() const;

  /// The largest change of the revolution's rate at a control point, as a fraction, that
  /// still counts as the rotator holding its speed (closure noise moves it < 0.1 %).
  static constexpr double steady_rate = 0.005;
  /// Whether the rotator held its speed at the last control point (false until two
  /// revolution rates are known, and after an unclosed segment).
  bool rate_steady() const { return steady_; }
  /// Control points in a row at which it held its speed.
  int steady_points() const { return steady_points_; }

  /// RMS of the prediction error e over the last revolutions [rad] (0 until measured).
  double misfit_rad() const;
  /// Control points checked (closed segments with a prediction before them).
  std::size_t checks() const { return checks_; }
  double last_error_rad() const { return last_e_; }
  /// Forgets the check's history (a new profile): the next control point's error, the old
  /// profile's, is not counted either.
  void restart_check();

 private:
  struct Segment {
    double alpha0 = 0.0, delta = 0.0, duration = 0.0;
  };
  static constexpr int max_segments = 16;
  double g_rate(const RippleProfile& profile) const;

  int magnets_;
  std::array<Segment, max_segments> segs_{};
  int n_segs_ = 0, next_seg_ = 0;
  bool anchored_ = false, valid_ = false;
  double t_ = 0.0, prev_alpha_ = 0.0;
  double g0_ = 0.0;     ///< G(α_k) with the profile at anchoring
  double rate_g_ = 0.0; ///< Ω̂ [G-rad/s]
  double e_ = 0.0, tau_ = 0.0;
  bool steady_ = false;
  int steady_points_ = 0;
  double last_e_ = 0.0;
  std::array<double, max_segments> e2_{};  ///< the last revolution's e² (a ring)
  std::size_t checks_ = 0;
  bool skip_check_ = false;
};

}  // namespace rimu
