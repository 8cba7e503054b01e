#include "core/sim/rate_schedule.hpp"

#include <algorithm>

namespace rimu::sim {

RateSchedule::RateSchedule() : RateSchedule({}, 0.0, 0.0) {}

RateSchedule::RateSchedule(const std::vector<Change>& changes, double ramp, double initial_rate) {
  pieces_.push_back(Piece{0.0, initial_rate, 0.0, 0.0});
  double rate = initial_rate;
  for (const Change& c : changes) {
    const double angle_at_change = angle(c.at);
    if (ramp > 0.0 && c.rate != rate) {
      const double slope = (c.rate - rate) / ramp;
      pieces_.push_back(Piece{c.at, rate, slope, angle_at_change});
      const double angle_at_end = angle_at_change + 0.5 * (rate + c.rate) * ramp;
      pieces_.push_back(Piece{c.at + ramp, c.rate, 0.0, angle_at_end});
      breakpoints_.push_back(c.at);
      breakpoints_.push_back(c.at + ramp);
    } else {
      pieces_.push_back(Piece{c.at, c.rate, 0.0, angle_at_change});
      breakpoints_.push_back(c.at);
    }
    rate = c.rate;
  }
}

std::size_t RateSchedule::piece_index(double t) const {
  // The last piece whose start is ≤ t (the first piece also covers t < 0).
  auto it = std::upper_bound(pieces_.begin() + 1, pieces_.end(), t,
                             [](double v, const Piece& p) { return v < p.t0; });
  return static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

const RateSchedule::Piece& RateSchedule::piece_at(double t) const { return pieces_[piece_index(t)]; }

double RateSchedule::rate_on(std::size_t piece, double t) const {
  const Piece& p = pieces_[piece];
  return p.r0 + p.slope * (t - p.t0);
}

double RateSchedule::rate(double t) const {
  const Piece& p = piece_at(t);
  return p.r0 + p.slope * (t - p.t0);
}

double RateSchedule::accel(double t) const { return piece_at(t).slope; }

double RateSchedule::angle(double t) const {
  const Piece& p = piece_at(t);
  const double dt = t - p.t0;
  return p.angle0 + p.r0 * dt + 0.5 * p.slope * dt * dt;
}

bool RateSchedule::still(double t0, double t1) const {
  // The rate is linear between breakpoints: zero at both ends and at every breakpoint in
  // between means zero throughout.
  if (rate(t0) != 0.0 || rate(t1) != 0.0) return false;
  return std::all_of(breakpoints_.begin(), breakpoints_.end(),
                     [&](double b) { return b <= t0 || b >= t1 || rate(b) == 0.0; });
}

}  // namespace rimu::sim
