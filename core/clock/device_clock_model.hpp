#pragma once
// The relation between the device's clock (SampleTimeFine) and a host clock, estimated
// from when the device's samples arrive on the host. Used to put host-timestamped reed
// edges (GPIO line, serial modem line) on the device's time axis.
#include "core/device_time.hpp"
#include "core/expected.hpp"
#include "core/clock/lower_envelope.hpp"
#include "core/fixed_ring.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rimu::clock {

/// Options of DeviceClockModel (config section reed.clock).
struct DeviceClockOptions {
  /// Arrivals are reduced to the least-delayed one per bucket of this many device seconds.
  double bucket_s = 0.5;
  /// The offset is the lower envelope over this recent window [s]: long enough to hold a
  /// few nearly undelayed arrivals, short enough to follow temperature-driven drift.
  double offset_window_s = 10.0;
  /// Also estimate the drift (slope) between the clocks.
  bool estimate_drift = true;
  /// Window of the drift fit [s] (a lower-envelope line through its buckets).
  double drift_window_s = 300.0;
  /// The slope is used once the drift window's buckets span at least this long [s].
  double drift_min_span_s = 30.0;
  /// Known constant part of the arrival delay [s] (e.g. the frame's transmit time at the
  /// baud rate): removed from the offset, which otherwise includes the least delay.
  double fixed_latency_s = 0.0;
  /// An arrival this far [s] *earlier* than the model predicts cannot be a delay: the
  /// device clock restarted or jumped; the model starts over. Device time going
  /// backwards also starts over.
  double reset_threshold_s = 0.5;
};

/// Checks the options; nullopt when they are usable, else the field and what is wrong
/// (offset_window_s: "must be >= bucket_s").
Expected<void> validate(const DeviceClockOptions& options);

/// Estimates host_time ≈ device_time + offset + drift · (device_time − reference).
///
/// Every arrival's host time is its device time plus the offset plus a non-negative
/// delay (transport, USB polling, scheduling). The least-delayed arrivals therefore lie
/// on a lower envelope; the minimum over a window is an estimate of the offset that is
/// immune to the (large, one-sided) delays, and a lower-envelope line over a longer window
/// gives the drift. The estimate includes the smallest delay seen in the window (the
/// irreducible part of the latency); set fixed_latency_s to remove a known part of it.
///
/// Pure computation: it never reads a clock. Pre-allocates at construction; observe()
/// does not allocate.
class DeviceClockModel {
 public:
  explicit DeviceClockModel(DeviceClockOptions options = {});

  /// One arrival: the device time stamped in a sample [ns] and the host time it was
  /// received [s]; the host clock must be the one the edges are stamped with
  /// (CLOCK_MONOTONIC by default). A non-finite host time is ignored.
  void observe(DeviceNs device_t, double host_t);

  /// True once at least one arrival was seen since the last (re)start.
  bool ready() const { return count_ > 0; }
  /// True once the drift is estimated (enough span in the drift window).
  bool drift_ready() const { return slope_valid_; }

  /// host − device at device time `device_t` [s] (requires ready()).
  double offset_at(DeviceNs device_t) const;
  /// The estimated drift d(host − device)/d(device) (0 until drift_ready()).
  double drift() const { return slope_valid_ ? slope_ : 0.0; }
  /// Host time [s] of a device time (requires ready()).
  double to_host(DeviceNs device_t) const;
  /// Device time of a host time [s] (requires ready()); saturated at the int64 range.
  DeviceNs to_device(double host_t) const;

  /// Arrivals used since the last (re)start.
  std::uint64_t observations() const { return count_; }
  /// How often the model started over (device clock restart, time going backwards).
  std::uint64_t resets() const { return resets_; }
  /// Forget everything (e.g. after a reconnect to a device that may have restarted).
  void reset();

  const DeviceClockOptions& options() const { return options_; }

 private:
  void close_bucket();
  void refit();
  /// A bucket point (relative coordinates) with the drift removed.
  double residual(const EnvelopePoint& p) const { return p.y - slope() * p.x; }
  double slope() const { return slope_valid_ ? slope_ : 0.0; }
  /// The envelope's level (relative y) before the drift.
  double level() const;
  /// host − host_ref_ at x device seconds after x_ref_.
  double host_since_ref(double x) const;

  DeviceClockOptions options_;
  FixedRing<EnvelopePoint> ring_;       // closed buckets, relative to (x_ref_, host_ref_ − x_ref_), oldest first
  std::vector<EnvelopePoint> ordered_;  // scratch: the ring in time order
  std::vector<EnvelopePoint> hull_;     // scratch for the envelope fit
  EnvelopePoint open_{};                // the bucket being filled (its least-delayed point)
  double open_start_ = 0.0;
  bool open_valid_ = false;
  // The fit works in seconds relative to the first arrival since the last start: device
  // times as differences from x_ref_ (doubles stay small whatever the device time).
  DeviceNs x_ref_ = 0;      // first device time since the last start
  double host_ref_ = 0.0;   // its host time [s]
  DeviceNs last_x_ = 0;
  double slope_ = 0.0;
  bool slope_valid_ = false;
  double closed_offset_ = 0.0;  // min residual over the closed buckets in the offset window
  bool closed_offset_valid_ = false;
  std::uint64_t count_ = 0;
  std::uint64_t resets_ = 0;
};

}  // namespace rimu::clock
