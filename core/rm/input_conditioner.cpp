#include "core/rm/input_conditioner.hpp"

#include <algorithm>
#include <cmath>

namespace rimu {

std::optional<BufferedSample> InputConditioner::condition(const ImuSample& s, double t, double axial_bias,
                                                          RmCounters& c) {
  ++c.samples;
  if (!std::isfinite(t) || !s.acc.allFinite() || !s.gyr.allFinite()) {
    ++c.samples_nonfinite;
    return std::nullopt;
  }
  if (have_ && !(t > last_t_)) {
    ++c.samples_out_of_order;
    return std::nullopt;
  }
  BufferedSample b;
  b.t = t;
  b.stamp = t;
  b.acc = s.acc;
  b.gyr = s.gyr;
  b.clipped = (s.status & status_bits::any_clip) != 0;
  b.rate = s.gyr.z() - axial_bias;
  double h = 0.0;
  if (have_) {
    h = t - last_t_;
    if (dt_count_ >= 4 && h > o_.gap_factor * nominal_dt_) {
      b.gap_before = true;
      ++c.gaps;
    } else {
      ++dt_count_;
      nominal_dt_ = dt_count_ <= 16 ? nominal_dt_ + (h - nominal_dt_) / dt_count_ : 0.99 * nominal_dt_ + 0.01 * h;
    }
  }
  // Where the sample's values hold (docs/method-implementation.md "What a sample is"): an
  // interval mean or increment at its interval's middle, a point value at its time (an HR
  // one behind the device's group delay).
  const bool interval = s.kind == SampleKind::increments || (s.kind == SampleKind::rates && o_.sampling == Sampling::mean);
  b.interval = interval;
  if (interval) {
    // The interval the mean is over: the actual one, the nominal one after a gap.
    const double span = have_ && !b.gap_before ? h : nominal_dt_;
    b.t = t - 0.5 * span;
    // A plain mean of components in the turning frame is the mid-frame value × sinc(Ω·h/2);
    // an increment (DeltaQ / DeltaV, already in the mid frame) has no such loss.
    if (s.kind == SampleKind::rates) {
      const double half_turn = 0.5 * b.rate * span;
      b.inplane_gain = std::abs(half_turn) > 1e-8 ? half_turn / std::sin(half_turn) : 1.0;
    }
  } else if (s.kind == SampleKind::high_rate) {
    b.t = t - o_.hr_delay_s;
  }
  if (have_ && !(b.t > last_mid_)) b.t = 0.5 * (last_mid_ + t);  // an interval shorter than the nominal after a gap
  if (have_) cum_ += 0.5 * (last_rate_ + b.rate) * (b.t - last_mid_);  // trapezoid (item 5 end)
  b.angle = cum_;
  if (b.clipped) ++c.samples_clipped;
  have_ = true;
  last_t_ = t;
  last_mid_ = b.t;
  last_rate_ = b.rate;
  last_h_ = h;
  return b;
}

}  // namespace rimu
