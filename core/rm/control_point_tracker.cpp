#include "core/rm/control_point_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/units.hpp"

namespace rimu {

ControlPointTracker::ControlPointTracker(const RmOptions& o, const MagnetCalibration& magnets)
    : o_(o), mag_(magnets), m_(magnets.magnets()), spacing_(two_pi / m_) {}

void ControlPointTracker::start_from_rest(double angle) {
  acquired_ = true;
  has_cp_ = false;
  from_rest_ = true;
  pos_ = 0;
  last_a_ = angle;
  rejects_ = 0;
}

void ControlPointTracker::lose() {
  acquired_ = false;
  has_cp_ = false;
  from_rest_ = false;
  rejects_ = 0;
}

int ControlPointTracker::magnet() const {
  const std::int64_t k = pos_ % m_;
  return static_cast<int>(k < 0 ? k + m_ : k);
}

double ControlPointTracker::median_width() const {
  const std::size_t n = widths_.size();
  if (n == 0) return 0.0;
  std::array<double, kWidths> w{};
  for (std::size_t i = 0; i < n; ++i) w[i] = widths_[i];
  const std::size_t mid = (n - 1) / 2;  // lower median: with 2 widths, the narrower
  std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(mid), w.begin() + static_cast<std::ptrdiff_t>(n));
  return w[mid];
}

bool ControlPointTracker::is_wide(double w) const {
  return widths_.size() + 1 >= static_cast<std::size_t>(m_) && w >= o_.wide_ratio * median_width();
}

void ControlPointTracker::add_width(double w) { widths_.push_back(w); }

TrackDecision ControlPointTracker::on_closure(const ClosureObservation& c) {
  const bool wide = o_.index == IndexAcquisition::wide && is_wide(c.width);
  const bool narrow = widths_.size() >= 3 && c.width < o_.min_width_ratio * median_width();
  if (!wide && !narrow) add_width(c.width);
  if (!acquired_) return acquire(c, wide);
  TrackDecision d;
  d.wide = wide;
  if (narrow) {
    d.kind = TrackDecision::Kind::spurious;
    return d;
  }
  // Step since the previous control point (or since rest), in true platform angle.
  const double step = (c.angle - last_a_) / scale_;
  const std::int64_t best_n = nearest_step(step, d.residual);
  const bool fits = std::abs(d.residual) <= o_.index_tolerance * spacing_;
  if (fits && best_n == 0 && !from_rest_) {
    // A step near 0: a spurious closure right after a control point. (From rest n = 0 is
    // magnet 0 itself: the platform rested just before it.)
    d.kind = TrackDecision::Kind::spurious;
    return d;
  }
  if (!fits) {
    // Off every magnet: spurious. Three in a row: the gyro angle no longer explains the
    // closures (e.g. a long gap), tracking is lost.
    if (++rejects_ >= 3) {
      lose();
      d.kind = TrackDecision::Kind::lost;
      return d;
    }
    d.kind = TrackDecision::Kind::spurious;
    return d;
  }
  return accept(c, best_n, wide, d);
}

TrackDecision ControlPointTracker::acquire(const ClosureObservation& c, bool wide) {
  TrackDecision d;
  d.wide = wide;
  if (!wide) return d;  // waiting; `wide`: this is magnet 0
  acquired_ = true;
  has_cp_ = true;
  pos_ = 0;
  last_a_ = c.angle;
  last_t_ = c.t;
  dir_ = 0;
  rejects_ = 0;
  d.kind = TrackDecision::Kind::acquired;
  d.magnet = 0;
  d.first = true;
  return d;
}

std::int64_t ControlPointTracker::nearest_step(double step, double& residual) const {
  // A step beyond any count of magnets (an absurd rate or time jump: 10²⁰ rad, ∞, NaN) fits
  // none; llround would overflow (found by tests/fuzz/rm_fuzz.cpp: LLONG_MIN − 1 below).
  const double steps = step / spacing_;
  const auto n0 = std::abs(steps) < 1e15 ? static_cast<std::int64_t>(std::llround(steps)) : 0;
  std::int64_t best_n = n0;
  residual = step - mag_.separation(pos_, n0);
  for (std::int64_t n = n0 - 1; n <= n0 + 1; n += 2) {
    const double res = step - mag_.separation(pos_, n);
    if (std::abs(res) < std::abs(residual)) {
      residual = res;
      best_n = n;
    }
  }
  return best_n;
}

TrackDecision ControlPointTracker::accept(const ClosureObservation& c, std::int64_t n, bool wide, TrackDecision d) {
  rejects_ = 0;
  const bool was_first = !has_cp_;
  const std::int64_t new_pos = pos_ + n;
  d.steps = n;
  d.known = mag_.separation(pos_, n);
  d.first = was_first;
  pos_ = new_pos;
  last_a_ = c.angle;
  last_t_ = c.t;
  has_cp_ = true;
  from_rest_ = false;
  if (n != 0) dir_ = n > 0 ? 1 : -1;
  d.magnet = magnet();
  d.kind = was_first ? TrackDecision::Kind::acquired : TrackDecision::Kind::accepted;
  if (wide && d.magnet != 0) {
    // The index magnet says otherwise: re-anchor here as magnet 0.
    pos_ = new_pos - d.magnet;
    d.magnet = 0;
    d.kind = TrackDecision::Kind::reacquired;
    d.first = true;
  }
  return d;
}

}  // namespace rimu
