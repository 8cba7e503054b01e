#pragma once
// The input stage: link bytes → xbus::StreamDecoder, whose samples and edges go straight to
// its sink (the core stage), the raw bytes to the recorder (ByteSink), each read's arrival
// to the host clock.
//
// Host-timed reed edges (gpio / modem sources) are mapped to device time and *spliced
// into the byte stream* as bridge frames, right before the first MTData2 frame that is
// not older than the edge. The decoder and the recorder both see that one stream, so the
// edge reaches the RM core in time order, and `rimud --replay` of the recording
// reproduces exactly what the live daemon computed.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/fixed_ring.hpp"
#include "daemon/pipeline/byte_sink.hpp"
#include "daemon/pipeline/host_clock.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "drivers/reed/host_edge.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

struct InputStageOptions {
  xbus::StreamDecoderOptions stream;
  /// Reed edges come from a host source (gpio / modem): splice them into the stream.
  bool host_edges = false;
  /// Host edges waiting for the MTData2 frame they precede.
  std::size_t max_pending_edges = 64;
};

class InputStage {
 public:
  /// `clock` gets each read's arrival; `tap` (may be null) the byte stream.
  InputStage(const InputStageOptions& options, HostClock& clock, ByteSink* tap);
  ~InputStage();
  InputStage(const InputStage&) = delete;
  InputStage& operator=(const InputStage&) = delete;

  /// A new link: a fresh decoder, whose samples and edges go to `sink` (the core stage),
  /// and a fresh clock model.
  void link_up(xbus::StreamSink& sink);
  /// The link is gone (its undecided bytes still go to the recorder).
  void link_down();

  /// Bytes read from the link at `at` (ignored while the link is down).
  void feed(std::span<const std::uint8_t> bytes, ArrivalTime at);
  /// End of input on the link (replay's end of file): the decoder decodes what its framing
  /// still holds back. The link stays up (its counters stay in status).
  void finish_input();

  /// A host-timed edge. Dropped (and counted) while the link is down or the clock model has
  /// seen no sample yet.
  void host_edge(const reed::HostEdge& edge);

  /// The counters for `status` (configuring and since_sample_s are not this stage's).
  CountersIn counters() const;

  bool link_is_up() const { return decoder_ != nullptr; }
  /// Frame / stream counters over every link so far.
  xbus::FrameParserCounters frame_counters() const;
  xbus::StreamCounters stream_counters() const;
  std::uint64_t host_edges_dropped() const { return host_edges_dropped_; }

 private:
  void feed_spliced(std::span<const std::uint8_t> bytes);
  void on_outer_frame(const xbus::Frame& f);
  void emit_upto(std::uint64_t offset);
  void emit(std::span<const std::uint8_t> bytes);
  void splice(const ReedEdge& edge);

  InputStageOptions options_;
  HostClock& clock_;
  ByteSink* tap_;
  std::unique_ptr<xbus::StreamDecoder> decoder_;  ///< null while the link is down
  xbus::FrameParserCounters frames_done_;         ///< of the links before this one
  xbus::StreamCounters stream_done_;

  // --- host-edge splicing -------------------------------------------------------------
  xbus::FrameParser outer_;                 ///< finds frame boundaries in the input
  std::vector<std::uint8_t> carry_;         ///< undecided input bytes from earlier reads
  std::uint64_t carry_offset_ = 0;          ///< input offset of carry_[0]
  std::span<const std::uint8_t> chunk_;     ///< the read being fed
  std::uint64_t chunk_offset_ = 0;          ///< input offset of chunk_[0]
  std::uint64_t emitted_ = 0;               ///< input bytes passed on so far
  FixedRing<ReedEdge> pending_;             ///< host edges waiting for their MTData2 frame
  std::vector<std::uint8_t> frame_scratch_; ///< one bridge frame
  std::uint16_t host_seq_ = 0;
  std::uint64_t host_edges_ = 0;
  std::uint64_t host_edges_dropped_ = 0;
};

}  // namespace rimu::pipeline
