#pragma once
// The best straight line lying below a set of points: the lower envelope of a cloud of
// (device time, host arrival − device time) observations, whose delays are all >= 0.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace rimu::clock {

/// One observation: x = device time, y = host arrival time − device time (both seconds).
struct EnvelopePoint {
  double x = 0.0;
  double y = 0.0;
};

/// A line y = intercept + slope * (x − x0).
struct EnvelopeLine {
  double x0 = 0.0;
  double intercept = 0.0;
  double slope = 0.0;
  /// The line's value at x.
  double at(double x) const { return intercept + slope * (x - x0); }
};

/// Fits the line that lies on or below every point and is as close to them as possible
/// (the least total vertical distance). That line is the lower convex hull's edge above
/// the points' mean x: the objective sum(y_i − line(x_i)) only depends on the line's
/// value at mean(x), which the hull maximises. Delays are non-negative, so this line is
/// the least-delayed estimate of (offset + drift · x) and is unmoved by large delays.
///
/// Points must be sorted by x (ties allowed). `scratch` is reused for the hull so that a
/// caller holding it allocates nothing once it has grown. Returns nullopt with fewer than
/// two distinct x values.
std::optional<EnvelopeLine> fit_lower_envelope(std::span<const EnvelopePoint> points,
                                               std::vector<EnvelopePoint>& scratch);

/// Convenience overload with its own scratch buffer (allocates).
std::optional<EnvelopeLine> fit_lower_envelope(std::span<const EnvelopePoint> points);

}  // namespace rimu::clock
