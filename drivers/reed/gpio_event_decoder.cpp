#include "drivers/reed/gpio_event_decoder.hpp"

#include <algorithm>
#include <cstring>

namespace rimu::reed {

GpioEventDecoder::GpioEventDecoder(std::uint32_t line, std::int64_t timestamp_shift_ns)
    : line_(line), shift_ns_(timestamp_shift_ns) {}

void GpioEventDecoder::feed(std::span<const std::byte> bytes, const std::function<void(const HostEdge&)>& on_edge) {
  while (!bytes.empty()) {
    const std::size_t take = std::min(record_size - partial_size_, bytes.size());
    std::memcpy(partial_.data() + partial_size_, bytes.data(), take);
    partial_size_ += take;
    bytes = bytes.subspan(take);
    if (partial_size_ == record_size) {
      gpio_v2_line_event event;
      std::memcpy(&event, partial_.data(), record_size);
      partial_size_ = 0;
      decode(event, on_edge);
    }
  }
}

void GpioEventDecoder::decode(const gpio_v2_line_event& event, const std::function<void(const HostEdge&)>& on_edge) {
  if (event.offset != line_) {
    ++stats_.other_line;
    return;
  }
  if (event.id != GPIO_V2_LINE_EVENT_RISING_EDGE && event.id != GPIO_V2_LINE_EVENT_FALLING_EDGE) {
    ++stats_.malformed;
    return;
  }
  // line_seqno counts this line's events from 1; a jump means the kernel's event buffer
  // overflowed and dropped some. Unsigned arithmetic handles the 2^32 wrap.
  const std::uint32_t expected = last_line_seqno_ + 1;
  const std::uint32_t lost = event.line_seqno - expected;
  last_line_seqno_ = event.line_seqno;
  HostEdge edge;
  edge.host_ns = static_cast<std::int64_t>(event.timestamp_ns) + shift_ns_;
  edge.closed = event.id == GPIO_V2_LINE_EVENT_RISING_EDGE;
  edge.lost_before = lost < 0x8000'0000u ? lost : 0;  // a seqno going backwards is not a loss
  ++stats_.events;
  stats_.lost += edge.lost_before;
  if (on_edge) on_edge(edge);
}

}  // namespace rimu::reed
