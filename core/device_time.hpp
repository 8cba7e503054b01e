#pragma once
// Device time: the device's clock as integer nanoseconds (issue 21 item 4).
//
// Why integers: a double of seconds has 0.25 s resolution at 1.5·10¹⁵ s, so a late or
// hostile SampleTimeFine could make 100 µs samples coincide. An int64 of nanoseconds keeps
// 1 ns everywhere in its range, ±2^63 ns = ±292 years.
// Why nanoseconds: SampleTimeFine's 100 µs ticks convert exactly (ticks · 100 000), and
// host-timed reed edges (GPIO, modem status lines) carry the kernel's ns timestamps.
// Doubles appear only as differences (seconds_between) inside the math, where they are
// small; wire formats (JSON `t`) keep seconds (to_seconds).
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace rimu {

/// A device time or a device-time difference [ns].
using DeviceNs = std::int64_t;

inline constexpr DeviceNs ns_per_second = 1'000'000'000;
inline constexpr DeviceNs ns_per_sample_time_fine = 100'000;  ///< one SampleTimeFine tick (100 µs)
inline constexpr DeviceNs device_ns_max = std::numeric_limits<DeviceNs>::max();
inline constexpr DeviceNs device_ns_min = std::numeric_limits<DeviceNs>::min();

/// Seconds, for wire formats and printing (exact to 1 ns below 2^53 ns ≈ 104 days).
constexpr double to_seconds(DeviceNs t) { return static_cast<double>(t) / 1e9; }

/// b − a in seconds, computed in integers first (exact, then one rounding). Saturates at the
/// int64 range when the difference overflows it (|b − a| ≥ 292 years).
inline double seconds_between(DeviceNs a, DeviceNs b) {
  DeviceNs d = 0;
  if (__builtin_sub_overflow(b, a, &d)) return b > a ? to_seconds(device_ns_max) : to_seconds(device_ns_min);
  return to_seconds(d);
}

/// Seconds as ns, rounded to the nearest ns and saturated at ±292 years; nullopt when not
/// finite (the caller rejects the value with its own message). For rimu-sim, tests and
/// recorded data given in seconds.
inline std::optional<DeviceNs> from_seconds(double s) {
  if (!std::isfinite(s)) return std::nullopt;
  const double ns = std::round(s * 1e9);
  // 2^63 is exactly representable; every double below it converts without overflow.
  if (ns >= 9223372036854775808.0) return device_ns_max;
  if (ns < -9223372036854775808.0) return device_ns_min;
  return static_cast<DeviceNs>(ns);
}

/// t + d, saturated at the int64 range.
constexpr DeviceNs add_ns(DeviceNs t, DeviceNs d) {
  DeviceNs r = 0;
  if (__builtin_add_overflow(t, d, &r)) return d > 0 ? device_ns_max : device_ns_min;
  return r;
}

/// t + s seconds, rounded to the nearest ns and saturated (non-finite s: saturated by sign,
/// NaN: t). For mapping a difference the math computed back onto the device axis.
inline DeviceNs add_seconds(DeviceNs t, double s) {
  if (std::isnan(s)) return t;
  if (std::isinf(s)) return s > 0 ? device_ns_max : device_ns_min;
  return add_ns(t, *from_seconds(s));
}

/// SampleTimeFine ticks (100 µs, already unwrapped past 2^32) as ns, exactly; saturated
/// beyond ±292 years (more than 2^64 ticks never come from a 32-bit counter's unwrap).
constexpr DeviceNs from_sample_time_fine(std::int64_t ticks) {
  DeviceNs r = 0;
  if (__builtin_mul_overflow(ticks, ns_per_sample_time_fine, &r)) return ticks > 0 ? device_ns_max : device_ns_min;
  return r;
}

}  // namespace rimu
