#pragma once
// Watches for the configured USB devices coming and going (libusb hotplug, own thread),
// so that a re-plugged development kit is reopened at once instead of at the next backoff.
#include "drivers/hotplug/usb_id.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace rimu::hotplug {

/// Options of the watcher (config section device.hotplug).
struct HotplugOptions {
  bool enabled = true;
  /// Devices to watch ("2639:0300" in the config).
  std::vector<UsbId> ids{xsens_mti_devkit};
  /// Also report devices already present at start as arrivals.
  bool enumerate_present = false;
};

/// Callbacks, run on the watcher's thread: keep them short and hand over to the I/O
/// thread (e.g. Reconnector::reconnect_now(), which posts).
struct HotplugCallbacks {
  std::function<void(const UsbId&)> on_arrival;
  std::function<void(const UsbId&)> on_departure;
};

/// libusb hotplug on its own thread. When hotplug cannot work here (libusb fails to
/// initialise, no USB at all, no hotplug capability) it logs that once, stays inactive
/// and never throws: the Reconnector's backoff still finds the device.
class HotplugWatcher {
 public:
  HotplugWatcher(HotplugOptions options, HotplugCallbacks callbacks);
  ~HotplugWatcher();
  HotplugWatcher(const HotplugWatcher&) = delete;
  HotplugWatcher& operator=(const HotplugWatcher&) = delete;

  /// True while the watcher thread is listening.
  bool active() const;
  /// Why it is inactive ("" when active, or "disabled").
  const std::string& inactive_reason() const { return reason_; }
  /// Stops the thread and releases libusb; idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string reason_;
};

}  // namespace rimu::hotplug
