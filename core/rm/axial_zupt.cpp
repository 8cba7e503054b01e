#include "core/rm/axial_zupt.hpp"

#include <cmath>

namespace rimu {

void AxialZupt::add(double residual, double duration) {
  if (!std::isfinite(residual) || !(duration > 0.0)) return;
  r_ += residual;
  d_ += duration;
  if (d_ > o_.axial_zupt_window_s) {  // the oldest fade
    const double k = o_.axial_zupt_window_s / d_;
    r_ *= k;
    d_ = o_.axial_zupt_window_s;
  }
}

std::optional<double> AxialZupt::update(double expected_rate, double one_plus_scale) {
  constexpr double min_standing_s = 5.0;
  if (d_ < min_standing_s) return std::nullopt;
  const double rate = r_ / d_ - expected_rate;  // corrected axial rate beyond the Earth's kept part
  const double change = rate * one_plus_scale;  // ω' = (ω − b)/(1 + s)
  if (!std::isfinite(change) || std::abs(change) > o_.axial_zupt_max_rad_s) {
    ++rejected_;
    r_ = 0.0;
    d_ = 0.0;
    return std::nullopt;
  }
  r_ -= rate * d_;  // as if the segments had been corrected with the new bias
  return change;
}

}  // namespace rimu
