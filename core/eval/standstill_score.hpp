#pragma once
// Scoring a standstill detector against the truth: both are piecewise-constant states over
// time (standing / moving / unknown), and the score is how long, and in how many separate
// intervals, the detector said the opposite of the truth.
#include <vector>

namespace rimu::eval {

enum class Motion { unknown = -1, moving = 0, standing = 1 };

/// A state over time: each change (t_k, s_k) holds from t_k until the next change; before
/// the first change the state is unknown.
class MotionTimeline {
 public:
  /// Appends a change at t (a change at or before the last one's time replaces the state
  /// from the last change on; the same state twice is kept as one change).
  void set(double t, Motion s);
  Motion at(double t) const;
  bool empty() const { return t_.empty(); }
  const std::vector<double>& change_times() const { return t_; }
  /// The first time at or after `from` the state is `s` (NaN when never).
  double first(Motion s, double from) const;

 private:
  std::vector<double> t_;
  std::vector<Motion> s_;
};

struct StandstillScore {
  double span_s = 0;                          ///< the scored span b − a
  double truth_standing_s = 0, truth_moving_s = 0;
  double missed_s = 0;  ///< truth standing, detector "moving" (a missed standstill)
  int missed_n = 0;     ///< … as separate intervals
  double false_s = 0;   ///< truth moving, detector "standing" (a false standstill)
  int false_n = 0;
  double unknown_s = 0;  ///< the detector had no state (before its first decision)
};

/// Scores `detector` against `truth` over [a, b]. An interval of a kind is a maximal span
/// where that mismatch holds without a break.
StandstillScore score_standstill(const MotionTimeline& truth, const MotionTimeline& detector, double a, double b);

}  // namespace rimu::eval
