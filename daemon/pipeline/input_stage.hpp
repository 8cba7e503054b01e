#pragma once
// The input stage: link bytes → xbus::StreamDecoder → SampleIn / EdgeIn to its sink (the
// core stage), the raw bytes to the recorder, and the host-clock mapping of the device
// time (DeviceClockModel, fed with each sample's arrival).
//
// Host-timed reed edges (gpio / modem sources) are mapped to device time and *spliced
// into the byte stream* as bridge frames, right before the first MTData2 frame that is
// not older than the edge. The decoder and the recorder both see that one stream, so the
// edge reaches the RM core in time order, and `rimud --replay` of the recording
// reproduces exactly what the live daemon computed.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/clock/device_clock_model.hpp"
#include "core/fixed_ring.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"
#include "drivers/reed/host_edge.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

/// Receives the stage's events (the core stage, a queue, or a test's vector).
class InputSink {
 public:
  virtual ~InputSink() = default;
  /// False when the event had to be dropped (a full queue).
  virtual bool push(const InputEvent& event) = 0;
};

/// Receives the byte stream as decoded (the recorder's producer side).
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  /// End of one read: hand over what is buffered.
  virtual void flush() {}
};

/// The host clocks at a read's completion [s].
struct ArrivalTime {
  double mono_s = 0.0;  ///< CLOCK_MONOTONIC (the clock host edges are stamped with)
  double unix_s = 0.0;  ///< CLOCK_REALTIME
  static ArrivalTime now();
};

struct InputStageOptions {
  xbus::StreamDecoderOptions stream;
  /// Reed edges come from a host source (gpio / modem): splice them into the stream.
  bool host_edges = false;
  /// Map device time to the host clock from the arrivals (SampleIn::unix_offset). Off in
  /// `rimud --replay`: a file's reads say nothing of when the device sent it.
  bool host_clock = true;
  clock::DeviceClockOptions clock;
  /// Host edges waiting for the MTData2 frame they precede.
  std::size_t max_pending_edges = 64;
};

class InputStage final : private xbus::StreamSink {
 public:
  /// `tap` (may be null) gets the byte stream; `sink` the events.
  InputStage(const InputStageOptions& options, InputSink& sink, PipelineStats& stats, ByteSink* tap);
  ~InputStage() override;
  InputStage(const InputStage&) = delete;
  InputStage& operator=(const InputStage&) = delete;

  /// A new link: a fresh decoder and clock model.
  void link_up(std::string_view description);
  /// The link is gone (its undecided bytes still go to the recorder).
  void link_down(std::string_view reason);
  /// configuring / configured / configure_failed, passed on in order.
  void link_note(LinkChange change, std::string_view text);
  /// A link note with the device's identity (configured).
  void link_note(const LinkIn& note);

  /// Bytes read from the link at `at`.
  void feed(std::span<const std::uint8_t> bytes, ArrivalTime at);
  /// End of input on the link (replay's end of file): the decoder decodes what its framing
  /// still holds back. The link stays up (its counters stay in status).
  void finish_input();

  /// A host-timed edge (on this thread). Dropped (and counted) while the link is down or
  /// the clock model has seen no sample yet.
  void host_edge(const reed::HostEdge& edge);

  /// Pushes the counters (CountersIn) as of `now_mono_s`.
  void publish_counters(double now_mono_s, bool configuring);

  bool link_is_up() const { return decoder_ != nullptr; }
  const clock::DeviceClockModel& clock_model() const { return clock_; }
  /// Frame / stream counters over every link so far.
  xbus::FrameParserCounters frame_counters() const;
  xbus::StreamCounters stream_counters() const;
  std::uint64_t host_edges_dropped() const { return host_edges_dropped_; }

 private:
  // xbus::StreamSink. The decoder hands runs of samples to on_samples: one virtual call
  // a batch, the samples then taken by the (final, so direct) on_sample.
  void on_sample(const ImuSample& s) override;
  void on_samples(std::span<const ImuSample> samples) override;
  void on_edge(const ReedEdge& e) override;

  void push(const InputEvent& e);
  void push_link(const LinkIn& l);
  bool flush_links();  ///< false while the queue is still full
  void feed_spliced(std::span<const std::uint8_t> bytes);
  void on_outer_frame(const xbus::Frame& f);
  void emit_upto(std::uint64_t offset);
  void emit(std::span<const std::uint8_t> bytes);
  void splice(const ReedEdge& edge);

  InputStageOptions options_;
  InputSink& sink_;
  PipelineStats& stats_;
  ByteSink* tap_;
  std::unique_ptr<xbus::StreamDecoder> decoder_;  ///< null while the link is down
  xbus::FrameParserCounters frames_done_;         ///< of the links before this one
  xbus::StreamCounters stream_done_;
  clock::DeviceClockModel clock_;
  ArrivalTime arrival_{};
  double last_t_ = 0.0;
  bool have_sample_ = false;
  double last_sample_mono_s_ = -1.0;

  // --- host-edge splicing -------------------------------------------------------------
  xbus::FrameParser outer_;                 ///< finds frame boundaries in the input
  std::vector<std::uint8_t> carry_;         ///< undecided input bytes from earlier reads
  std::uint64_t carry_offset_ = 0;          ///< input offset of carry_[0]
  std::span<const std::uint8_t> chunk_;     ///< the read being fed
  std::uint64_t chunk_offset_ = 0;          ///< input offset of chunk_[0]
  std::uint64_t emitted_ = 0;               ///< input bytes passed on so far
  FixedRing<LinkIn, 8> links_;              ///< link changes waiting for room in the queue
  FixedRing<ReedEdge> pending_;             ///< host edges waiting for their MTData2 frame
  std::vector<std::uint8_t> frame_scratch_; ///< one bridge frame
  std::uint16_t host_seq_ = 0;
  std::uint64_t host_edges_ = 0;
  std::uint64_t host_edges_dropped_ = 0;
};


}  // namespace rimu::pipeline
