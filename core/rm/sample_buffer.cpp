#include "core/rm/sample_buffer.hpp"

namespace rimu {

SampleBuffer::SampleBuffer(std::size_t capacity) : data_(capacity < 4 ? 4 : capacity) {}

bool SampleBuffer::push(const BufferedSample& s) { return data_.push_back(s); }

std::size_t SampleBuffer::upper_index(double t) const {
  std::size_t lo = 0;
  std::size_t hi = size();
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if ((*this)[mid].t > t) hi = mid; else lo = mid + 1;
  }
  return lo;
}

double SampleBuffer::angle_at(double t) const {
  if (empty()) return 0.0;
  if (t <= front().t) return front().angle;
  if (t >= back().t) return back().angle;
  const std::size_t j = upper_index(t);  // 1 ≤ j < size()
  const BufferedSample& a = (*this)[j - 1];
  const BufferedSample& b = (*this)[j];
  const double h = b.t - a.t;
  const double tau = t - a.t;
  // ∫ of the linear rate from a.t to t.
  return a.angle + a.rate * tau + (b.rate - a.rate) * tau * tau / (2.0 * h);
}

double SampleBuffer::rate_at(double t) const {
  if (empty()) return 0.0;
  if (t <= front().t) return front().rate;
  if (t >= back().t) return back().rate;
  const std::size_t j = upper_index(t);
  const BufferedSample& a = (*this)[j - 1];
  const BufferedSample& b = (*this)[j];
  const double w = (t - a.t) / (b.t - a.t);
  return a.rate + w * (b.rate - a.rate);
}

double SampleBuffer::time_at_angle(double target, double t_lo, double t_hi) const {
  const double a_lo = angle_at(t_lo), a_hi = angle_at(t_hi);
  const double sgn = a_hi >= a_lo ? 1.0 : -1.0;
  if (sgn * (target - a_lo) <= 0.0) return t_lo;
  if (sgn * (target - a_hi) >= 0.0) return t_hi;
  // Bisection: a closure spans a few samples and comes a few times a revolution.
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (t_lo + t_hi);
    if (m <= t_lo || m >= t_hi) break;
    if (sgn * (angle_at(m) - target) < 0.0) t_lo = m; else t_hi = m;
  }
  return 0.5 * (t_lo + t_hi);
}

void SampleBuffer::drop_before(double t) {
  // Keeps the last sample with t_i ≤ t. Called for every sample, which usually drops one
  // or none: popping from the front is amortised O(1) (a binary search cost 11 % of replay).
  while (data_.size() >= 2 && data_[1].t <= t) data_.pop_front();
}

}  // namespace rimu
