#include "core/clock/device_clock_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rimu::clock {
namespace {
// The buckets of the longest window, and two more (the one closing, one partly out).
std::size_t bucket_capacity(const DeviceClockOptions& o) {
  const double window = std::max(o.drift_window_s, o.offset_window_s);
  return static_cast<std::size_t>(std::ceil(window / o.bucket_s)) + 2;
}
}  // namespace

Expected<void> validate(const DeviceClockOptions& o) {
  if (!(o.bucket_s > 0.0)) return Error::at(&o.bucket_s, "/bucket_s", "must be > 0");
  if (!(o.offset_window_s >= o.bucket_s)) return Error::at(&o.offset_window_s, "/offset_window_s", "must be >= bucket_s");
  if (!(o.drift_window_s >= o.offset_window_s))
    return Error::at(&o.drift_window_s, "/drift_window_s", "must be >= offset_window_s");
  if (!(o.drift_min_span_s > 0.0) || o.drift_min_span_s > o.drift_window_s) {
    return Error::at(&o.drift_min_span_s, "/drift_min_span_s", "must be > 0 and <= drift_window_s");
  }
  if (!(o.fixed_latency_s >= 0.0) || !std::isfinite(o.fixed_latency_s)) {
    return Error::at(&o.fixed_latency_s, "/fixed_latency_s", "must be a finite value >= 0");
  }
  if (!(o.reset_threshold_s > 0.0)) return Error::at(&o.reset_threshold_s, "/reset_threshold_s", "must be > 0");
  return {};
}

DeviceClockModel::DeviceClockModel(DeviceClockOptions options)
    : options_(options), ring_(bucket_capacity(options)) {
  ordered_.reserve(ring_.capacity());
  hull_.reserve(ring_.capacity());
}

void DeviceClockModel::reset() {
  ring_.clear();
  open_valid_ = false;
  slope_valid_ = false;
  slope_ = 0.0;
  closed_offset_valid_ = false;
  count_ = 0;
}

void DeviceClockModel::observe(DeviceNs device_t, double host_t) {
  if (!std::isfinite(host_t)) {
    return;
  }
  if (count_ > 0) {
    const bool backwards = device_t < last_x_;
    const bool impossible_early =
        host_t < to_host(device_t) + options_.fixed_latency_s - options_.reset_threshold_s;
    if (backwards || impossible_early) {
      reset();
      ++resets_;
    }
  }
  if (count_ == 0) {
    x_ref_ = device_t;
    host_ref_ = host_t;
  }
  ++count_;
  last_x_ = device_t;
  // Relative coordinates: device seconds since x_ref_, and (host − device) less the first's.
  const double x = seconds_between(x_ref_, device_t);
  const EnvelopePoint p{x, (host_t - host_ref_) - x};
  if (open_valid_ && p.x >= open_start_ + options_.bucket_s) {
    close_bucket();
  }
  if (!open_valid_) {
    open_ = p;
    open_start_ = p.x;
    open_valid_ = true;
  } else if (p.y < open_.y) {
    open_ = p;
  }
}

void DeviceClockModel::close_bucket() {
  ring_.push_back(open_);  // full: the oldest goes
  open_valid_ = false;
  // Drop buckets older than the longest window.
  const double window = std::max(options_.drift_window_s, options_.offset_window_s);
  while (ring_.size() > 1 && ring_.front().x < open_.x - window) ring_.pop_front();
  refit();
}

void DeviceClockModel::refit() {
  ordered_.clear();
  for (std::size_t i = 0; i < ring_.size(); ++i) ordered_.push_back(ring_[i]);
  const double newest = ordered_.back().x;
  if (options_.estimate_drift) {
    // The drift window's buckets.
    auto first = std::find_if(ordered_.begin(), ordered_.end(), [&](const EnvelopePoint& q) {
      return q.x >= newest - options_.drift_window_s;
    });
    const std::span<const EnvelopePoint> span(first, ordered_.end());
    if (span.size() >= 2 && span.back().x - span.front().x >= options_.drift_min_span_s) {
      if (const auto line = fit_lower_envelope(span, hull_)) {
        slope_ = line->slope;
        slope_valid_ = true;
      }
    }
  }
  closed_offset_valid_ = false;
  for (const EnvelopePoint& q : ordered_) {
    if (q.x < newest - options_.offset_window_s) {
      continue;
    }
    const double r = residual(q);
    if (!closed_offset_valid_ || r < closed_offset_) {
      closed_offset_ = r;
      closed_offset_valid_ = true;
    }
  }
}

double DeviceClockModel::level() const {
  double level = 0.0;
  bool have = false;
  if (closed_offset_valid_) {
    level = closed_offset_;
    have = true;
  }
  if (open_valid_) {
    const double r = residual(open_);
    if (!have || r < level) {
      level = r;
    }
  }
  return level;
}

double DeviceClockModel::host_since_ref(double x) const { return x + level() + slope() * x - options_.fixed_latency_s; }

double DeviceClockModel::offset_at(DeviceNs device_t) const {
  const double x = seconds_between(x_ref_, device_t);
  return (host_ref_ - to_seconds(x_ref_)) + (host_since_ref(x) - x);
}

double DeviceClockModel::to_host(DeviceNs device_t) const { return host_ref_ + host_since_ref(seconds_between(x_ref_, device_t)); }

DeviceNs DeviceClockModel::to_device(double host_t) const {
  // host − host_ref = x + level + b·x − latency, x = device − x_ref [s]  →  x = (host − host_ref − level + latency) / (1 + b)
  const double x = (host_t - host_ref_ - level() + options_.fixed_latency_s) / (1.0 + slope());
  return add_seconds(x_ref_, x);
}

}  // namespace rimu::clock
