#pragma once
// Turns the bytes read from a GPIO line request fd (struct gpio_v2_line_event records)
// into reed edges, counting the edges the kernel dropped (line_seqno gaps). Pure: fed
// from any byte source, in pieces of any size.
#include "drivers/reed/host_edge.hpp"

#include <linux/gpio.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace rimu::reed {

/// Counters of the decoder, for `status`.
struct GpioDecoderStats {
  std::uint64_t events = 0;       ///< records decoded into edges
  std::uint64_t lost = 0;         ///< edges missing according to line_seqno
  std::uint64_t malformed = 0;    ///< records with an unknown event id
  std::uint64_t other_line = 0;   ///< records for a line we did not ask for
};

/// Decoder of gpio_v2_line_event records for one line.
class GpioEventDecoder {
 public:
  static constexpr std::size_t record_size = sizeof(gpio_v2_line_event);
  static_assert(record_size == 48, "gpio_v2_line_event is 48 bytes in the uAPI");

  /// `line`: the offset requested. `timestamp_shift_ns` is added to every kernel
  /// timestamp (negative debounce compensation).
  explicit GpioEventDecoder(std::uint32_t line, std::int64_t timestamp_shift_ns = 0);

  /// Consumes `bytes`; calls `on_edge` for every complete record. A partial record is kept
  /// for the next call. With the kernel's ACTIVE_LOW flag applied, a rising event is the
  /// line becoming active, i.e. the switch closing, whatever the wiring.
  void feed(std::span<const std::byte> bytes, const std::function<void(const HostEdge&)>& on_edge);

  const GpioDecoderStats& stats() const { return stats_; }

 private:
  void decode(const gpio_v2_line_event& event, const std::function<void(const HostEdge&)>& on_edge);

  std::uint32_t line_;
  std::int64_t shift_ns_;
  std::array<std::byte, record_size> partial_{};
  std::size_t partial_size_ = 0;
  std::uint32_t last_line_seqno_ = 0;  // 0: no event yet (the kernel counts from 1)
  GpioDecoderStats stats_;
};

}  // namespace rimu::reed
