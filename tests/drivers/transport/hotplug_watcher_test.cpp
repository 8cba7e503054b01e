// USB hotplug: the id text, and a watcher that starts and stops cleanly with no device.
//
// These tests need transport_test to link rimu_hotplug (tests/CMakeLists.txt). That link
// also brings libusb's include directory, which is how this file knows: without it, the
// tests below are replaced by one skipped test saying so, and the program still builds.
#include <gtest/gtest.h>

#if __has_include(<libusb.h>)
#include "drivers/hotplug/hotplug_watcher.hpp"
#include "drivers/hotplug/usb_id.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <utility>

namespace rimu::hotplug {
namespace {

TEST(UsbId, ParsesVidPid) {
  EXPECT_EQ(*parse_usb_id("2639:0300"), (UsbId{0x2639, 0x0300}));
  EXPECT_EQ(*parse_usb_id("2639:0300"), xsens_mti_devkit);
  EXPECT_EQ(*parse_usb_id("403:6001"), (UsbId{0x0403, 0x6001}));
  EXPECT_EQ(*parse_usb_id("ABCD:ef01"), (UsbId{0xABCD, 0xEF01}));
  EXPECT_EQ(to_string(UsbId{0x2639, 0x0300}), "2639:0300");
  EXPECT_EQ(to_string(UsbId{0x403, 0x6001}), "0403:6001");
}

TEST(UsbId, RejectsMalformedIdsNamingTheProblem) {
  const std::string no_colon = "no ':'";
  const std::string vendor = "vendor part is not 1-4 hex digits";
  const std::string product = "product part is not 1-4 hex digits";
  const std::pair<const char*, std::string> cases[] = {
      {"26390300", no_colon}, {"2639-0300", no_colon}, {"2639:", product},  {":0300", vendor},
      {"12345:0300", vendor}, {"2639:03000", product}, {"xyz:0300", vendor}, {"", no_colon}};
  for (const auto& [bad, why] : cases) {
    const Expected<UsbId> r = parse_usb_id(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().kind, ErrorKind::invalid) << bad;
    EXPECT_EQ(r.error().pointer, "") << bad;  // the caller names where the text came from
    EXPECT_EQ(r.error().text(),
              "bad USB id \"" + std::string(bad) + "\": " + why + " (expected VID:PID in hex, like 2639:0300)");
  }
}

TEST(HotplugWatcher, StartsAndStopsCleanlyWithNoDevice) {
  int events = 0;
  HotplugCallbacks cb;
  cb.on_arrival = [&](const UsbId&) { ++events; };
  cb.on_departure = [&](const UsbId&) { ++events; };
  HotplugOptions o;
  o.enumerate_present = true;
  HotplugWatcher watcher(o, cb);
  // Either it listens (a machine with USB) or it says why not; it never throws.
  if (!watcher.active()) {
    EXPECT_FALSE(watcher.inactive_reason().empty());
  }
  std::cout << "hotplug watcher here: " << (watcher.active() ? "active" : watcher.inactive_reason()) << "\n";
  watcher.stop();
  EXPECT_FALSE(watcher.active());
  watcher.stop();  // idempotent
  EXPECT_EQ(events, 0);
}

/// Entries of a /proc/self directory ("fd": open descriptors, "task": threads).
std::size_t count_entries(const char* dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(std::string("/proc/self/") + dir)) ++n;
  return n;
}

/// Threads that have been joined may show in /proc a moment longer (the kernel wakes the
/// joiner before it removes the task): waits up to 2 s for the count to come down.
std::size_t threads_after_join(std::size_t expected) {
  std::size_t n = count_entries("task");
  for (int i = 0; i < 200 && n > expected; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    n = count_entries("task");
  }
  return n;
}

TEST(HotplugWatcher, RepeatedConstructionAndDestruction) {
  // A first instance may set up process-wide state once (libusb's, the log's); every one
  // after it must give back all it took: descriptors (libusb's eventfds, timerfd, netlink
  // socket) and its thread.
  std::string reason;
  bool active = false;
  {
    HotplugWatcher first(HotplugOptions{}, HotplugCallbacks{});
    active = first.active();
    reason = first.inactive_reason();
  }
  const std::size_t fds = count_entries("fd");
  const std::size_t threads = count_entries("task");
  for (int i = 0; i < 5; ++i) {
    HotplugWatcher watcher(HotplugOptions{}, HotplugCallbacks{});
    // Each instance works as the first did: listening, or inactive saying the same why.
    EXPECT_EQ(watcher.active(), active) << i;
    EXPECT_EQ(watcher.inactive_reason(), reason) << i;
    EXPECT_EQ(watcher.active(), watcher.inactive_reason().empty()) << i << ": " << watcher.inactive_reason();
    if (watcher.active()) {
      EXPECT_GT(count_entries("task"), threads) << i << ": its thread runs";
    }
    watcher.stop();
    EXPECT_FALSE(watcher.active()) << i;
    EXPECT_EQ(threads_after_join(threads), threads) << i << ": stop() joins the thread";
  }
  EXPECT_EQ(count_entries("fd"), fds) << "descriptors leaked";
  EXPECT_EQ(threads_after_join(threads), threads) << "threads leaked";
}

TEST(HotplugWatcher, DisabledDoesNothing) {
  HotplugOptions o;
  o.enabled = false;
  HotplugWatcher watcher(o, HotplugCallbacks{});
  EXPECT_FALSE(watcher.active());
  EXPECT_EQ(watcher.inactive_reason(), "disabled");
}

}  // namespace
}  // namespace rimu::hotplug
#else
TEST(HotplugWatcher, NeedsRimuHotplugLinkedIntoTransportTest) {
  GTEST_SKIP() << "transport_test does not link rimu_hotplug: add it to transport_test's libraries in "
                  "tests/CMakeLists.txt to run the hotplug tests";
}
#endif
