#pragma once
// A commanded rate over time: piecewise constant levels joined by linear ramps. Used for the
// platform's turn rate (locked, spin-up, stop, restart, reversal) and the vehicle's yaw rate.
#include <cstddef>
#include <vector>

namespace rimu::sim {

class RateSchedule {
 public:
  /// At time `at` the rate starts to ramp linearly from its current value to `rate`,
  /// reaching it `ramp` seconds later.
  struct Change {
    double at = 0.0;
    double rate = 0.0;
  };

  /// A constant zero rate.
  RateSchedule();
  /// `changes` sorted by time, each at least `ramp` after the previous one (checked by the
  /// options' validate()); before the first change the rate is `initial_rate`.
  RateSchedule(const std::vector<Change>& changes, double ramp, double initial_rate = 0.0);

  double rate(double t) const;
  /// d(rate)/dt; at a ramp's end the value on the right.
  double accel(double t) const;
  /// ∫₀ᵗ rate dt (exact: the rate is piecewise linear).
  double angle(double t) const;
  /// Times where the rate's slope jumps (ramp starts and ends), ascending.
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// True when the rate is zero over all of [t0, t1].
  bool still(double t0, double t1) const;

  /// The linear piece that holds time t (for integrators: evaluating one piece across a
  /// substep that ends on a step change uses the rate before the step, not after it).
  std::size_t piece_index(double t) const;
  double rate_on(std::size_t piece, double t) const;
  double accel_on(std::size_t piece) const { return pieces_[piece].slope; }

 private:
  struct Piece {
    double t0 = 0.0;
    double r0 = 0.0;
    double slope = 0.0;
    double angle0 = 0.0;  ///< ∫ rate up to t0
  };
  const Piece& piece_at(double t) const;

  std::vector<Piece> pieces_;  ///< pieces_[0].t0 = −∞ conceptually; each lasts to the next's t0
  std::vector<double> breakpoints_;
};

}  // namespace rimu::sim
