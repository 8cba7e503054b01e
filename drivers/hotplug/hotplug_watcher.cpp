#include "drivers/hotplug/hotplug_watcher.hpp"

#include <libusb.h>
#include <spdlog/spdlog.h>

#include <sys/time.h>

#include <utility>

namespace rimu::hotplug {

struct HotplugWatcher::Impl {
  /// One registered VID:PID, handed to libusb as the callback's user data.
  struct Entry {
    Impl* impl = nullptr;
    UsbId id;
    libusb_hotplug_callback_handle handle = 0;
  };

  HotplugCallbacks callbacks;
  libusb_context* ctx = nullptr;
  std::vector<std::unique_ptr<Entry>> entries;
  std::atomic<bool> stopping{false};
  std::atomic<bool> running{false};
  std::thread thread;

  static int LIBUSB_CALL on_event(libusb_context*, libusb_device*, libusb_hotplug_event event, void* user) {
    auto* entry = static_cast<Entry*>(user);
    Impl& self = *entry->impl;
    if (self.stopping.load()) return 0;
    if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED) {
      spdlog::info("USB device {} arrived", to_string(entry->id));
      if (self.callbacks.on_arrival) self.callbacks.on_arrival(entry->id);
    } else if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT) {
      spdlog::info("USB device {} left", to_string(entry->id));
      if (self.callbacks.on_departure) self.callbacks.on_departure(entry->id);
    }
    return 0;  // stay registered
  }

  /// Sets up libusb; returns "" or why hotplug is unavailable.
  std::string start(const HotplugOptions& options) {
    if (const int rc = libusb_init(&ctx); rc != 0) {
      ctx = nullptr;
      return std::string("libusb cannot initialise (") + libusb_error_name(rc) + "): no USB here?";
    }
    if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) == 0) {
      return "libusb has no hotplug support on this system";
    }
    for (const UsbId& id : options.ids) {
      auto entry = std::make_unique<Entry>();
      entry->impl = this;
      entry->id = id;
      const int flags = options.enumerate_present ? LIBUSB_HOTPLUG_ENUMERATE : 0;
      const int rc = libusb_hotplug_register_callback(
          ctx, static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
          static_cast<libusb_hotplug_flag>(flags), id.vendor, id.product, LIBUSB_HOTPLUG_MATCH_ANY, &Impl::on_event,
          entry.get(), &entry->handle);
      if (rc != LIBUSB_SUCCESS) {
        return std::string("libusb hotplug registration for ") + to_string(id) + " failed (" +
               libusb_error_name(rc) + ")";
      }
      entries.push_back(std::move(entry));
    }
    running = true;
    thread = std::thread([this] { loop(); });
    return {};
  }

  void loop() {
    while (!stopping.load()) {
      timeval tv{1, 0};  // a safety net; stop() interrupts the wait at once
      int completed = 0;
      const int rc = libusb_handle_events_timeout_completed(ctx, &tv, &completed);
      if (rc != 0 && rc != LIBUSB_ERROR_INTERRUPTED && rc != LIBUSB_ERROR_TIMEOUT) {
        spdlog::warn("USB hotplug watcher stopped: {}", libusb_error_name(rc));
        break;
      }
    }
    running = false;
  }

  void shutdown() {
    stopping = true;
    if (thread.joinable()) {
      libusb_interrupt_event_handler(ctx);
      thread.join();
    }
    if (ctx != nullptr) {
      for (const auto& entry : entries) libusb_hotplug_deregister_callback(ctx, entry->handle);
      entries.clear();
      libusb_exit(ctx);
      ctx = nullptr;
    }
  }
};

HotplugWatcher::HotplugWatcher(HotplugOptions options, HotplugCallbacks callbacks) {
  if (!options.enabled || options.ids.empty()) {
    reason_ = "disabled";
    return;
  }
  impl_ = std::make_unique<Impl>();
  impl_->callbacks = std::move(callbacks);
  reason_ = impl_->start(options);
  if (!reason_.empty()) {
    spdlog::info("USB hotplug unavailable, relying on reconnect retries: {}", reason_);
    impl_->shutdown();
    impl_.reset();
  }
}

HotplugWatcher::~HotplugWatcher() { stop(); }

bool HotplugWatcher::active() const { return impl_ && impl_->running.load(); }

void HotplugWatcher::stop() {
  if (impl_) {
    impl_->shutdown();
    impl_.reset();
  }
}

}  // namespace rimu::hotplug
