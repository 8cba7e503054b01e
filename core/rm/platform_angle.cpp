#include "core/rm/platform_angle.hpp"

#include <algorithm>
#include <cmath>

#include "core/rm/ripple_profile.hpp"
#include "core/units.hpp"

namespace rimu {

PlatformAngle::PlatformAngle(int magnets) : magnets_(std::clamp(magnets, 1, max_segments)) {}

void PlatformAngle::invalidate() {
  anchored_ = valid_ = false;
  n_segs_ = next_seg_ = 0;
  e_ = 0.0;
}

double PlatformAngle::g_rate(const RippleProfile& profile) const {
  // The revolution's G-rate while the rotator holds its speed; the newest segment's alone
  // while it changes (spin-up, a speed change: a revolution's mean would lag by half a turn)
  // or until that is known (the first whole revolution after spin-up or a broken segment:
  // the spin-up's own segments would otherwise be in it).
  const bool whole = steady_ || n_segs_ < magnets_;
  const int newest = (next_seg_ + magnets_ - 1) % magnets_;
  double g = 0.0, t = 0.0;
  for (int i = 0; i < n_segs_; ++i) {
    if (!whole && i != newest) continue;
    const Segment& s = segs_[static_cast<std::size_t>(i)];
    g += profile.g(s.alpha0 + s.delta) - profile.g(s.alpha0);
    t += s.duration;
  }
  return t > 0.0 ? g / t : 0.0;
}

void PlatformAngle::restart_check() {
  e2_.fill(0.0);
  checks_ = 0;
  skip_check_ = true;
}

double PlatformAngle::revolution_rate() const {
  if (n_segs_ < magnets_) return 0.0;
  double a = 0.0, t = 0.0;
  for (int i = 0; i < n_segs_; ++i) {
    a += segs_[static_cast<std::size_t>(i)].delta;
    t += segs_[static_cast<std::size_t>(i)].duration;
  }
  return t > 0.0 ? a / t : 0.0;
}

void PlatformAngle::on_control_point(double t, double alpha, double delta, bool closed, double theta_before,
                                     const RippleProfile& profile) {
  const bool had = valid_ && std::isfinite(theta_before);
  const double rate_before = revolution_rate();
  if (closed && anchored_ && t > t_) {
    segs_[static_cast<std::size_t>(next_seg_)] = Segment{prev_alpha_, delta, t - t_};
    next_seg_ = (next_seg_ + 1) % magnets_;
    n_segs_ = std::min(n_segs_ + 1, magnets_);
  } else if (!closed) {
    n_segs_ = next_seg_ = 0;  // the rate starts again from the next closed segment
  }
  const double rate_now = revolution_rate();
  steady_ = rate_now != 0.0 && rate_before != 0.0 && std::abs(rate_now - rate_before) <= steady_rate * std::abs(rate_now);
  steady_points_ = steady_ ? steady_points_ + 1 : 0;
  // The prediction's error at this control point, the wrap taken out (|e| ≪ π).
  double e = had ? std::remainder(theta_before - alpha, two_pi) : 0.0;
  if (had && closed && !skip_check_) {
    last_e_ = e;
    e2_[checks_ % static_cast<std::size_t>(magnets_)] = e * e;
    ++checks_;
  }
  if (had) skip_check_ = false;
  // A jump of more than a quarter spacing is no prediction error but a restart (a stall, a
  // missed closure the tracker resolved): taken, not faded.
  if (std::abs(e) > 0.25 * std::abs(delta)) e = 0.0;
  anchored_ = true;
  t_ = t;
  prev_alpha_ = alpha;
  g0_ = profile.g(alpha);
  rate_g_ = g_rate(profile);
  valid_ = n_segs_ > 0 && rate_g_ != 0.0;
  e_ = valid_ ? e : 0.0;
  // Faded over half the next segment's expected duration.
  tau_ = valid_ ? 0.5 * std::abs(delta / rate_g_) : 0.0;
}

PlatformAngle::Value PlatformAngle::at(double t, const RippleProfile& profile) const {
  const double u = t - t_;
  Value v;
  v.theta = profile.theta_of_g(g0_ + rate_g_ * u);
  v.rate = rate_g_ * profile.rate_factor(v.theta);
  if (tau_ > 0.0 && u < tau_) {
    v.theta += e_ * (1.0 - std::max(0.0, u) / tau_);
    if (u >= 0.0) v.rate -= e_ / tau_;
  }
  return v;
}

double PlatformAngle::misfit_rad() const {
  const std::size_t n = std::min(checks_, static_cast<std::size_t>(magnets_));
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += e2_[i];
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace rimu
