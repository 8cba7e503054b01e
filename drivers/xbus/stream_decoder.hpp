#pragma once
// The ingest stage: an Xbus byte stream -> ImuSample, ReedEdge and other messages.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "core/imu_sample.hpp"
#include "core/reed_edge.hpp"
#include "drivers/xbus/bridge_edge.hpp"
#include "drivers/xbus/frame_parser.hpp"
#include "drivers/xbus/increments.hpp"
#include "drivers/xbus/mtdata2.hpp"
#include "drivers/xbus/mtdata2_fast_layout.hpp"
#include "drivers/xbus/sample_sequence.hpp"

namespace rimu::xbus {

/// Settings of a StreamDecoder.
struct StreamDecoderOptions {
  std::uint8_t bridge_mid = default_bridge_mid;  ///< `reed.bridge_mid`
  double frame_delay_us = 0.0;                   ///< `bridge.frame_delay_us`
  std::size_t max_payload = default_max_payload;
  /// `device.inertial`: which items a frame with both rates and increments is read from.
  InertialInput inertial = InertialInput::rates;
  /// `sensor.deltav_frame`: the frame a DeltaV is in (turned into the interval's mid frame).
  DeltaVFrame deltav_frame = DeltaVFrame::end;
  /// The output interval before the first SampleTimeFine step (1 / `device.output_rate_hz`).
  double nominal_interval_s = 0.01;
};

/// What a StreamDecoder has produced and dropped (framing counters are separate).
struct StreamCounters {
  std::uint64_t mtdata2 = 0;            ///< MTData2 frames seen
  std::uint64_t samples = 0;            ///< ImuSample emitted
  std::uint64_t lost_samples = 0;       ///< samples missing according to PacketCounter gaps
  std::uint64_t mtdata2_errors = 0;     ///< MTData2 payloads that failed to decode, or with a DeltaQ/DeltaV not finite or not a unit quaternion
  std::uint64_t no_time = 0;            ///< MTData2 without SampleTimeFine (skipped)
  std::uint64_t no_motion = 0;          ///< MTData2 without acceleration or rate of turn (skipped)
  std::uint64_t time_wraps = 0;         ///< SampleTimeFine wraps past 2^32
  std::uint64_t time_regressions = 0;   ///< SampleTimeFine steps backwards that are no wrap
  std::uint64_t edges = 0;              ///< ReedEdge emitted
  std::uint64_t lost_edges = 0;         ///< edges missing according to bridge seq gaps
  std::uint64_t bad_edges = 0;          ///< bridge frames with a bad payload, level or repeated seq
  std::uint64_t edges_without_time = 0; ///< bridge frames before any timed MTData2 (skipped)
  std::uint64_t messages = 0;           ///< other frames passed through
};

/**
 * @brief Receives what a StreamDecoder produces, in stream order.
 *
 * Called synchronously from StreamDecoder::feed(); the Frame spans are valid only
 * during the call.
 */
class StreamSink {
 public:
  virtual ~StreamSink() = default;
  /// One IMU sample (from an MTData2 with time and motion data).
  virtual void on_sample(const ImuSample& sample) = 0;
  /// Consecutive IMU samples with nothing else between them in the stream (the decoder
  /// hands a run of identical-layout frames over at once); by default one on_sample() each.
  virtual void on_samples(std::span<const ImuSample> samples) {
    for (const ImuSample& s : samples) on_sample(s);
  }
  /// One reed-switch edge from a bridge frame.
  virtual void on_edge(const ReedEdge& edge) = 0;
  /// Any frame that is neither MTData2 nor a bridge edge (acks, errors, replies).
  virtual void on_message(const Frame& frame) { (void)frame; }
  /// A frame dropped by the decoder (not by framing), with the reason.
  virtual void on_rejected(const Frame& frame, std::string_view reason) {
    (void)frame;
    (void)reason;
  }
};

/**
 * @brief Turns bytes into samples, edges and messages (the daemon's and replay's ingest).
 *
 * - ImuSample: t_ns = SampleTimeFine unwrapped past its 2^32 wrap × 100 000, exactly (so
 *   the first sample's time is its own SampleTimeFine in ns); acc = AccelerationHR if present, else
 *   Acceleration; gyr = RateOfTurnHR if present, else RateOfTurn (kind high_rate when an HR
 *   item is read, else rates); status = StatusWord
 *   (or StatusByte, else 0); counter = PacketCounter (else 0). PacketCounter gaps
 *   (mod 2^16) are counted as lost samples.
 * - With `inertial` = increments, acc and gyr come from DeltaV and DeltaQ when the frame has
 *   both: the means over the output interval (IncrementRates: gyr = rotation vector of
 *   DeltaQ / dt, acc = DeltaV / dt turned into the interval's mid frame, kind increments);
 *   a frame without them falls back to
 *   Acceleration / RateOfTurn (Xsens' own interval means), never to the HR items (point
 *   values). A DeltaQ not finite or not a unit quaternion, or a DeltaV not finite, is an
 *   mtdata2_errors count and on_rejected(). With `rates`, a frame that has only the
 *   increments is skipped (no_motion) with a reason that names device.inertial.
 * - ReedEdge: t_ns = time of the last MTData2 with a time + frame_delay_us + elapsed_us;
 *   lost_before = gap in seq (mod 2^16); level 1 = closed.
 * - MTData2 without SampleTimeFine, or without acceleration or rate of turn, is counted and
 *   passed to on_rejected() with a reason, as are payloads that fail to decode.
 *
 * A run of frames with the layout of the last MTData2 (Mtdata2FastLayout) is checked and
 * decoded in place, without the general parser, and its samples are handed over together
 * through StreamSink::on_samples(); anything else goes through the FrameParser. The result
 * and the counters are the same either way. Nothing is allocated per frame or sample.
 */
class StreamDecoder {
 public:
  explicit StreamDecoder(StreamSink& sink, StreamDecoderOptions options = {});

  /// Decodes the next chunk of the stream (any size).
  void feed(std::span<const std::uint8_t> chunk);

  /// End of input: decodes what the framing still holds back.
  void finish();

  const FrameParserCounters& frame_counters() const { return parser_.counters(); }
  StreamCounters counters() const {
    StreamCounters c = counters_;
    c.lost_samples = sequence_.lost_samples;
    c.time_wraps = sequence_.time_wraps;
    c.time_regressions = sequence_.time_regressions;
    return c;
  }
  const StreamDecoderOptions& options() const { return options_; }

  /// SampleTimeFine of the last MTData2 that had one (none before the first).
  std::optional<std::uint32_t> last_sample_time_fine() const {
    return sequence_.have_time ? std::optional<std::uint32_t>(sequence_.last_stf) : std::nullopt;
  }

 private:
  /// Decodes the frames of the learned layout that start p[0..n) back to back; the bytes
  /// consumed.
  std::size_t fast_run(const std::uint8_t* p, std::size_t n);
  template <std::size_t Blocks>
  std::size_t fast_run_blocks(const std::uint8_t* p, std::size_t n);
  /// How many bytes at p[0..n) to feed the general parser next: up to the end of the frame
  /// that starts there, or of the skipped bytes before the next 0xFA, or all of them.
  std::size_t parser_step(const std::uint8_t* p, std::size_t n) const;
  void handle(const Frame& frame);
  void handle_mtdata2(const Frame& frame);
  void handle_bridge(const Frame& frame);

  StreamSink& sink_;
  StreamDecoderOptions options_;
  FrameParser parser_;
  StreamCounters counters_;  ///< all but the sequence's counts
  Mtdata2Sample mtdata2_;   ///< the full decoder's result (frames the fast path declines)
  Mtdata2FastLayout fast_;  ///< the repeated layout, decoded by offsets
  std::array<ImuSample, 32> batch_{};  ///< samples of the current fast run not yet handed over

  SampleSequence sequence_;  ///< counter and time continuity (its counts feed counters())
  IncrementRates increments_;  ///< the output interval of DeltaQ / DeltaV
  bool have_seq_ = false;
  std::uint16_t last_seq_ = 0;
  std::uint64_t edge_regressions_ = 0;  ///< sequence_.time_regressions when the edge count was last taken afresh
};

}  // namespace rimu::xbus
