#pragma once
// The host clocks' view of the device time: the arrival of each read (ArrivalTime) and the
// DeviceClockModel fed with every sample's arrival. The input stage gives it the arrival
// of each read and maps host-timed reed edges with it; the core stage stamps each sample
// (UNIX − device offset, the imu messages' host_time). Off in `rimud --replay`: a file's
// reads say nothing of when the device sent it.
#include <optional>

#include "core/clock/device_clock_model.hpp"
#include "core/reed_edge.hpp"
#include "drivers/reed/host_edge.hpp"

namespace rimu::pipeline {

/// The host clocks at a read's completion [s].
struct ArrivalTime {
  double mono_s = 0.0;  ///< CLOCK_MONOTONIC (the clock host edges are stamped with)
  double unix_s = 0.0;  ///< CLOCK_REALTIME
  static ArrivalTime now();
};

class HostClock {
 public:
  explicit HostClock(bool enabled = true, const clock::DeviceClockOptions& options = {});

  /// A new link: the device's clock may have started over.
  void reset() {
    model_.reset();
    have_sample_ = false;
  }
  /// A read completed at `at`; its samples follow.
  void arrived(ArrivalTime at) { arrival_ = at; }

  /// One sample of the current read (device time `t`), every one the decoder hands out:
  /// observed; the UNIX − device offset [s] once the model has one (never while off).
  std::optional<double> stamp(DeviceNs t) {
    last_sample_mono_s_ = arrival_.mono_s;
    last_sample_t_ = t;
    have_sample_ = true;
    if (!enabled_) return std::nullopt;
    model_.observe(t, arrival_.mono_s);
    if (!model_.ready()) return std::nullopt;
    return model_.offset_at(t) + (arrival_.unix_s - arrival_.mono_s);
  }

  /// A host-timed edge on the device's time axis (nullopt: no mapping yet, or off).
  std::optional<ReedEdge> to_device(const reed::HostEdge& edge) const;

  /// Host seconds since the last sample's read at `now_mono_s` (−1: no sample yet).
  double since_sample_s(double now_mono_s) const;

  /// Device time of the last sample stamped on this link (none yet: nullopt).
  std::optional<DeviceNs> last_sample_t() const {
    return have_sample_ ? std::optional<DeviceNs>(last_sample_t_) : std::nullopt;
  }

  const clock::DeviceClockModel& model() const { return model_; }

 private:
  bool enabled_;
  clock::DeviceClockModel model_;
  ArrivalTime arrival_{};
  double last_sample_mono_s_ = -1.0;
  DeviceNs last_sample_t_ = 0;
  bool have_sample_ = false;
};

}  // namespace rimu::pipeline
