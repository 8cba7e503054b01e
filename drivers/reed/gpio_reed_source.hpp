#pragma once
// Reed edges from a GPIO line: the kernel timestamps each edge in its interrupt handler,
// a thread here reads the records and hands over HostEdges.
#include "drivers/reed/gpio_event_decoder.hpp"
#include "drivers/reed/gpio_line_request.hpp"
#include "drivers/reed/host_edge.hpp"

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace rimu::reed {

/// Callbacks of a reed source, run on the source's thread (hand the edge to the pipeline
/// thread, e.g. through a lock-free queue).
struct ReedCallbacks {
  std::function<void(const HostEdge&)> on_edge;
  /// The source stopped for good (device gone, read error), with what to check.
  std::function<void(const std::string& reason)> on_error;
};

/// Reads gpio_v2_line_event records from a request fd on its own thread.
class GpioReedSource {
 public:
  /// Requests the configured line (throws std::system_error with a clear message when it
  /// cannot) and starts reading.
  GpioReedSource(const GpioOptions& options, ReedCallbacks callbacks);
  /// Reads from an already open request fd (taking ownership): the kernel's, or in tests
  /// the read end of a pipe or socketpair carrying the same records.
  GpioReedSource(int request_fd, std::uint32_t line, std::int64_t timestamp_shift_ns, ReedCallbacks callbacks);
  ~GpioReedSource();
  GpioReedSource(const GpioReedSource&) = delete;
  GpioReedSource& operator=(const GpioReedSource&) = delete;

  /// Stops the thread (wakes it through an eventfd) and closes the fd; idempotent.
  void stop();
  /// Counters (read them after stop(), or accept a racy snapshot).
  GpioDecoderStats stats() const;

 private:
  void run();

  int fd_ = -1;
  int wake_fd_ = -1;
  GpioEventDecoder decoder_;
  ReedCallbacks callbacks_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace rimu::reed
