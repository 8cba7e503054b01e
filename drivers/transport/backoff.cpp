#include "drivers/transport/backoff.hpp"

#include <cmath>

namespace rimu::transport {

Expected<void> validate(const BackoffOptions& o) {
  if (o.initial.count() < 0) return Error::at(&o.initial, "/initial", "must be >= 0");
  if (o.max < o.initial) return Error::at(&o.max, "/max", "must be >= initial");
  if (!(o.factor >= 1.0) || !std::isfinite(o.factor)) return Error::at(&o.factor, "/factor", "must be a finite value >= 1");
  return {};
}

std::chrono::milliseconds backoff_delay(const BackoffOptions& o, std::uint32_t attempt) {
  const double initial = static_cast<double>(o.initial.count());
  const double cap = static_cast<double>(o.max.count());
  // Computed in floating point and capped before converting, so it cannot overflow.
  const double delay = initial * std::pow(o.factor, static_cast<double>(attempt));
  if (!(delay < cap)) {
    return o.max;
  }
  return std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(std::llround(delay)));
}

}  // namespace rimu::transport
