#include "core/eval/standstill_score.hpp"

#include <algorithm>
#include <cmath>

namespace rimu::eval {

void MotionTimeline::set(double t, Motion s) {
  while (!t_.empty() && t <= t_.back()) {
    t_.pop_back();
    s_.pop_back();
  }
  if (!s_.empty() && s_.back() == s) return;
  t_.push_back(t);
  s_.push_back(s);
}

Motion MotionTimeline::at(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  if (it == t_.begin()) return Motion::unknown;
  return s_[static_cast<std::size_t>(it - t_.begin()) - 1];
}

double MotionTimeline::first(Motion s, double from) const {
  if (at(from) == s) return from;
  for (std::size_t k = 0; k < t_.size(); ++k)
    if (t_[k] > from && s_[k] == s) return t_[k];
  return NAN;
}

StandstillScore score_standstill(const MotionTimeline& truth, const MotionTimeline& detector, double a, double b) {
  StandstillScore r;
  if (!(b > a)) return r;
  r.span_s = b - a;
  std::vector<double> cuts = {a, b};
  for (const auto* tl : {&truth, &detector})
    for (double t : tl->change_times())
      if (t > a && t < b) cuts.push_back(t);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  bool in_missed = false, in_false = false;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double t0 = cuts[k], d = cuts[k + 1] - t0;
    const Motion tr = truth.at(t0), de = detector.at(t0);  // constant on [t0, t1)
    if (tr == Motion::standing) r.truth_standing_s += d;
    if (tr == Motion::moving) r.truth_moving_s += d;
    if (de == Motion::unknown) r.unknown_s += d;
    const bool missed = tr == Motion::standing && de == Motion::moving;
    const bool wrong = tr == Motion::moving && de == Motion::standing;
    if (missed) {
      r.missed_s += d;
      if (!in_missed) ++r.missed_n;
    }
    if (wrong) {
      r.false_s += d;
      if (!in_false) ++r.false_n;
    }
    in_missed = missed;
    in_false = wrong;
  }
  return r;
}

}  // namespace rimu::eval
