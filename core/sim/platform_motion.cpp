#include "core/sim/platform_motion.hpp"

#include <cmath>

#include "core/sim/rotations.hpp"

namespace rimu::sim {
namespace {

RateSchedule make_schedule(const PlatformOptions& o) {
  std::vector<RateSchedule::Change> changes;
  changes.push_back({o.locked_s, o.rate_dps * deg_to_rad});
  for (const RateChange& c : o.changes) changes.push_back({c.at_s, c.rate_dps * deg_to_rad});
  return RateSchedule(changes, o.ramp_s, 0.0);
}

}  // namespace

double hermite_angle(const PlatformState& a, const PlatformState& b, double t) {
  const double h = b.t - a.t;
  if (h <= 0.0) return b.theta;
  const double s = (t - a.t) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * a.theta + (s3 - 2 * s2 + s) * h * a.rate + (-2 * s3 + 3 * s2) * b.theta +
         (s3 - s2) * h * b.rate;
}

PlatformMotion::PlatformMotion(const PlatformOptions& options, double max_step)
    : schedule_(make_schedule(options)), max_step_(max_step) {
  for (const RippleHarmonic& r : options.ripple) {
    ripple_.push_back({static_cast<double>(r.harmonic), r.amplitude, r.phase_deg * deg_to_rad});
  }
  state_ = make_state(0.0, 0.0);
}

double PlatformMotion::ripple_factor(double theta) const {
  double f = 1.0;
  for (const Harmonic& h : ripple_) f += h.amplitude * std::sin(h.k * theta + h.phase);
  return f;
}

double PlatformMotion::ripple_slope(double theta) const {
  double d = 0.0;
  for (const Harmonic& h : ripple_) d += h.amplitude * h.k * std::cos(h.k * theta + h.phase);
  return d;
}

PlatformState PlatformMotion::make_state(double t, double theta) const {
  const double r = schedule_.rate(t);
  const double f = ripple_factor(theta);
  PlatformState s;
  s.t = t;
  s.theta = theta;
  s.rate = r * f;
  s.accel = schedule_.accel(t) * f + r * ripple_slope(theta) * s.rate;
  return s;
}

PlatformState PlatformMotion::rk4(const PlatformState& s, double t1) const {
  const double h = t1 - s.t;
  // One linear piece of r(t) for the whole substep (substeps end on the pieces' borders), so
  // the end state carries the rate just before a step change: the substep's Hermite curve
  // stays exact up to it.
  const std::size_t piece = schedule_.piece_index(s.t + 0.5 * h);
  auto f = [&](double t, double theta) { return schedule_.rate_on(piece, t) * ripple_factor(theta); };
  const double k1 = f(s.t, s.theta);
  const double k2 = f(s.t + 0.5 * h, s.theta + 0.5 * h * k1);
  const double k3 = f(s.t + 0.5 * h, s.theta + 0.5 * h * k2);
  const double k4 = f(t1, s.theta + h * k3);
  PlatformState e;
  e.t = t1;
  e.theta = s.theta + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  const double r = schedule_.rate_on(piece, t1);
  const double fr = ripple_factor(e.theta);
  e.rate = r * fr;
  e.accel = schedule_.accel_on(piece) * fr + r * ripple_slope(e.theta) * e.rate;
  return e;
}

}  // namespace rimu::sim
