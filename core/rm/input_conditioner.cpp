#include "core/rm/input_conditioner.hpp"

#include <cmath>

namespace rimu {

std::optional<BufferedSample> InputConditioner::condition(const ImuSample& s, double axial_bias,
                                                          RmCounters& c) {
  ++c.samples;
  if (!std::isfinite(s.t) || !s.acc.allFinite() || !s.gyr.allFinite()) {
    ++c.samples_nonfinite;
    return std::nullopt;
  }
  if (have_ && !(s.t > last_t_)) {
    ++c.samples_out_of_order;
    return std::nullopt;
  }
  BufferedSample b;
  b.t = s.t;
  b.acc = s.acc;
  b.gyr = s.gyr;
  b.clipped = (s.status & status_bits::any_clip) != 0;
  b.rate = s.gyr.z() - axial_bias;
  double h = 0.0;
  if (have_) {
    h = s.t - last_t_;
    if (dt_count_ >= 4 && h > o_.gap_factor * nominal_dt_) {
      b.gap_before = true;
      ++c.gaps;
    } else {
      ++dt_count_;
      nominal_dt_ = dt_count_ <= 16 ? nominal_dt_ + (h - nominal_dt_) / dt_count_ : 0.99 * nominal_dt_ + 0.01 * h;
    }
    cum_ += 0.5 * (last_rate_ + b.rate) * h;  // trapezoid (item 5 end)
  }
  b.angle = cum_;
  if (b.clipped) ++c.samples_clipped;
  have_ = true;
  last_t_ = s.t;
  last_rate_ = b.rate;
  last_h_ = h;
  return b;
}

}  // namespace rimu
