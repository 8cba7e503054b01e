#include "daemon/pipeline/input_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "daemon/pipeline/counter_sum.hpp"
#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/mtdata2_writer.hpp"
#include "drivers/xbus/xdi.hpp"

namespace rimu::pipeline {

InputStage::InputStage(const InputStageOptions& options, HostClock& clock, ByteSink* tap)
    : options_(options),
      clock_(clock),
      tap_(tap),
      outer_(xbus::FrameParserOptions{options.stream.max_payload}),
      pending_(options.host_edges ? std::max<std::size_t>(1, options.max_pending_edges) : 1) {
  if (options_.host_edges) {
    carry_.reserve(2 * (options_.stream.max_payload + 16));
    frame_scratch_.reserve(32);
  }
}

InputStage::~InputStage() = default;

void InputStage::link_up(xbus::StreamSink& sink) {
  decoder_ = std::make_unique<xbus::StreamDecoder>(sink, options_.stream);
  clock_.reset();
  outer_.reset();
  carry_.clear();
  carry_offset_ = chunk_offset_ = emitted_ = 0;
  pending_.clear();
}

void InputStage::link_down() {
  if (decoder_) {
    frames_done_ = frames_done_ + decoder_->frame_counters();
    stream_done_ = stream_done_ + decoder_->counters();
    decoder_.reset();
  }
  if (tap_ && !carry_.empty()) {
    tap_->write(carry_);  // the recording keeps every byte received
    tap_->flush();
  }
  carry_.clear();
  host_edges_dropped_ += pending_.size();
  pending_.clear();
}

xbus::FrameParserCounters InputStage::frame_counters() const {
  return decoder_ ? frames_done_ + decoder_->frame_counters() : frames_done_;
}

xbus::StreamCounters InputStage::stream_counters() const {
  return decoder_ ? stream_done_ + decoder_->counters() : stream_done_;
}

CountersIn InputStage::counters() const {
  CountersIn c;
  c.frames = frame_counters();
  c.stream = stream_counters();
  c.link_up = link_is_up();
  c.host_edges = host_edges_;
  c.host_edges_dropped = host_edges_dropped_;
  return c;
}

void InputStage::feed(std::span<const std::uint8_t> bytes, ArrivalTime at) {
  if (!decoder_ || bytes.empty()) return;
  clock_.arrived(at);
  if (options_.host_edges) {
    feed_spliced(bytes);
  } else {
    if (tap_) tap_->write(bytes);
    decoder_->feed(bytes);
  }
  if (tap_) tap_->flush();
}

void InputStage::finish_input() {
  if (!decoder_) return;
  if (options_.host_edges && !carry_.empty()) {  // the bytes held back for splicing
    emit(carry_);
    emitted_ += carry_.size();
    carry_offset_ += carry_.size();
    carry_.clear();
    if (tap_) tap_->flush();
  }
  decoder_->finish();
}

// ---- host edges ----------------------------------------------------------------------

void InputStage::host_edge(const reed::HostEdge& edge) {
  ++host_edges_;
  const std::optional<ReedEdge> mapped = options_.host_edges && decoder_ ? clock_.to_device(edge) : std::nullopt;
  if (!mapped) {
    ++host_edges_dropped_;
    return;
  }
  if (!pending_.push_back(*mapped)) ++host_edges_dropped_;  // full: the oldest went
}

void InputStage::feed_spliced(std::span<const std::uint8_t> bytes) {
  chunk_ = bytes;
  chunk_offset_ = carry_offset_ + carry_.size();
  outer_.feed(bytes, [this](const xbus::Frame& f) { on_outer_frame(f); });
  // Everything before the parser's first undecided byte can go; the rest waits.
  const std::uint64_t decided = outer_.offset() - outer_.pending();
  emit_upto(decided);
  // Keep input [decided, end of this read) for the next read.
  if (decided >= chunk_offset_) {
    carry_.assign(chunk_.begin() + static_cast<std::ptrdiff_t>(decided - chunk_offset_), chunk_.end());
  } else {
    carry_.erase(carry_.begin(), carry_.begin() + static_cast<std::ptrdiff_t>(decided - carry_offset_));
    carry_.insert(carry_.end(), chunk_.begin(), chunk_.end());
  }
  carry_offset_ = decided;
  chunk_ = {};
}

void InputStage::on_outer_frame(const xbus::Frame& f) {
  if (pending_.empty() || f.mid != xbus::mtdata2_mid) return;
  const std::optional<std::uint32_t> stf = xbus::peek_sample_time_fine(f.payload);
  if (!stf) return;
  emit_upto(f.offset);  // the decoder now knows every frame before this one
  DeviceNs t = from_sample_time_fine(*stf);
  if (const std::optional<DeviceNs> last_t = clock_.last_sample_t()) {
    const std::optional<std::uint32_t> last = decoder_->last_sample_time_fine();
    if (last) {
      const std::uint32_t forward = *stf - *last;  // mod 2^32, like the decoder's unwrap
      t = forward < 0x80000000u ? add_ns(*last_t, from_sample_time_fine(forward))
                                : add_ns(*last_t, -from_sample_time_fine(*last - *stf));
    }
  }
  while (!pending_.empty() && pending_.front().t_ns <= t) {
    const ReedEdge e = pending_.front();
    pending_.pop_front();
    splice(e);
  }
}

void InputStage::emit(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  if (tap_) tap_->write(bytes);
  decoder_->feed(bytes);
}

void InputStage::emit_upto(std::uint64_t offset) {
  if (offset <= emitted_) return;
  if (emitted_ < chunk_offset_) {  // from the carried bytes first
    const std::uint64_t stop = std::min(offset, chunk_offset_);
    emit(std::span<const std::uint8_t>(carry_).subspan(emitted_ - carry_offset_, stop - emitted_));
    emitted_ = stop;
  }
  if (offset > emitted_) {
    emit(chunk_.subspan(emitted_ - chunk_offset_, offset - emitted_));
    emitted_ = offset;
  }
}

void InputStage::splice(const ReedEdge& edge) {
  const std::optional<DeviceNs> last_t = clock_.last_sample_t();
  if (!last_t) {
    ++host_edges_dropped_;  // no MTData2 to time it from
    return;
  }
  const double us = seconds_between(*last_t, edge.t_ns) * 1e6 - options_.stream.frame_delay_us;
  const double clamped = std::clamp(std::round(us), 0.0, static_cast<double>(std::numeric_limits<std::uint32_t>::max()));
  host_seq_ = static_cast<std::uint16_t>(host_seq_ + 1 + edge.lost_before);
  xbus::BridgeEdge b;
  b.seq = host_seq_;
  b.level = edge.closed ? 1 : 0;
  b.elapsed_us = static_cast<std::uint32_t>(clamped);
  frame_scratch_.clear();
  xbus::append_bridge_edge_frame(frame_scratch_, b, options_.stream.bridge_mid);
  emit(frame_scratch_);
}

}  // namespace rimu::pipeline
