#include "core/clock/lower_envelope.hpp"

namespace rimu::clock {
namespace {

/// Twice the signed area of (a, b, c): > 0 when c lies left of a→b (a counter-clockwise turn).
double cross(const EnvelopePoint& a, const EnvelopePoint& b, const EnvelopePoint& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

}  // namespace

std::optional<EnvelopeLine> fit_lower_envelope(std::span<const EnvelopePoint> points,
                                               std::vector<EnvelopePoint>& scratch) {
  if (points.size() < 2 || !(points.back().x > points.front().x)) {
    return std::nullopt;
  }
  // Work relative to the first point so that large absolute times keep their precision.
  const double x0 = points.front().x;
  const double y0 = points.front().y;
  double sum_x = 0.0;
  scratch.clear();
  for (const EnvelopePoint& raw : points) {
    const EnvelopePoint p{raw.x - x0, raw.y - y0};
    sum_x += p.x;
    // Equal x: only the lowest point can be on the lower hull.
    if (!scratch.empty() && scratch.back().x == p.x) {
      if (p.y >= scratch.back().y) {
        continue;
      }
      scratch.pop_back();
    }
    // Monotone chain, lower half: drop points that would make a clockwise (or straight) turn.
    while (scratch.size() >= 2 && cross(scratch[scratch.size() - 2], scratch.back(), p) <= 0.0) {
      scratch.pop_back();
    }
    scratch.push_back(p);
  }
  const double mean_x = sum_x / static_cast<double>(points.size());
  // The hull edge whose x-range holds the mean (the mean lies inside [first, last]).
  std::size_t i = 0;
  while (i + 2 < scratch.size() && scratch[i + 1].x < mean_x) {
    ++i;
  }
  const EnvelopePoint& a = scratch[i];
  const EnvelopePoint& b = scratch[i + 1];
  const double slope = (b.y - a.y) / (b.x - a.x);
  EnvelopeLine line;
  line.x0 = x0;
  line.slope = slope;
  line.intercept = y0 + a.y - slope * a.x;  // value at x0
  return line;
}

std::optional<EnvelopeLine> fit_lower_envelope(std::span<const EnvelopePoint> points) {
  std::vector<EnvelopePoint> scratch;
  scratch.reserve(points.size());
  return fit_lower_envelope(points, scratch);
}

}  // namespace rimu::clock
