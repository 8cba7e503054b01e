#pragma once
// Online magnet angles (METHOD.md item 4).
#include <array>
#include <cstdint>

namespace rimu {

/// Each magnet's angle from the gyro angle per segment, normalised to 360° per
/// revolution and averaged over revolutions. Magnet 0 ≡ 0 by definition of the body frame.
///
/// A revolution runs from a control point at magnet 0 to the control point one revolution
/// (±M magnet steps) later; each control point in between gives its magnet the fraction of
/// the revolution's gyro angle travelled so far. Only fractions enter, so the axial gyro's
/// bias and scale drop out, and the rate profile does not matter. Missed closures simply
/// leave their magnet out of that revolution; a broken segment restarts the revolution, and
/// a revolution that puts a magnet more than a quarter spacing from its nominal place (an
/// extra or a lost closure the indexing did not see) is left out whole.
class MagnetCalibration {
 public:
  static constexpr int kMax = 16;
  MagnetCalibration(int magnets, bool enabled);

  int magnets() const { return m_; }
  /// Angle of magnet k in [0, 2π): the estimate, or nominal k·2π/M before one is known.
  double angle(int k) const;
  using Angles = std::array<double, kMax>;
  /// angle(k) of magnets 0..M−1 [rad], 0 beyond.
  Angles angles() const;
  /// Unwrapped angle of absolute magnet position p (p mod M is the magnet).
  double position(std::int64_t p) const;
  /// Known signed angle travelled from absolute position p to p + n.
  double separation(std::int64_t p, std::int64_t n) const { return position(p + n) - position(p); }

  /// A control point at absolute position p with cumulative gyro angle a; segment_ok is
  /// false when the segment ending here cannot be trusted (gap, overflow, direction change).
  /// Returns true when a revolution completed and the angles were updated.
  bool on_control_point(std::int64_t p, double a, bool segment_ok);
  void restart() { open_ = false; }
  /// Saved angles as if from `revs` revolutions (capped at 16 so that new ones still count).
  void load(const double* angles, int revs);
  int revolutions() const { return revs_; }
  /// How far the last update (on_control_point true) moved the angles: the largest change
  /// of one [rad].
  double last_move() const { return moved_; }

 private:
  /// The revolution collected (pts_, each point's angle in [0, 2π) and its magnet) enters the means.
  void add_revolution();

  int m_;
  bool enabled_;
  std::array<double, kMax> sum_{};
  std::array<int, kMax> count_{};
  int revs_ = 0;
  double moved_ = 0.0;
  // The revolution being collected.
  bool open_ = false;
  std::int64_t p0_ = 0;
  double a0_ = 0.0;
  int n_pts_ = 0;
  std::array<std::int64_t, 4 * kMax> pts_p_{};
  std::array<double, 4 * kMax> pts_a_{};
};

}  // namespace rimu
