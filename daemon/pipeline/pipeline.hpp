#pragma once
// The pipeline: the stages as members in data-flow order, each calling the next directly on
// one thread (docs/daemon.md draws the way of a sample):
//
//   bytes → InputStage ─(StreamDecoder: StreamSink)→ CoreStage ─(RmEngine: RmSink)→
//           OutputStage ─(MessageSink)→ the Publisher (live) or a JsonlSink (replay)
//
// `rimud` (LiveDaemon, DeviceLink) and `rimud --replay` both construct this and differ only
// in their transport (a reconnecting device link, the I/O thread's status timer; a file read
// as fast as it goes, `status` paced by device time) and in their MessageSink.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/rm/rm_options.hpp"
#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/host_clock.hpp"
#include "daemon/pipeline/input_stage.hpp"
#include "daemon/pipeline/output_stage.hpp"

namespace rimu::pipeline {

struct PipelineOptions {
  InputStageOptions input;
  /// Map device time to the host clock from the arrivals (host_time). Off in replay.
  bool host_clock = true;
  clock::DeviceClockOptions clock;
  RmOptions rm;
  OutputStageOptions output;
  /// > 0: a `status` every that many seconds of device time (replay). Live: 0, the I/O
  /// thread's timer calls status().
  double device_status_period_s = 0.0;
};

class Pipeline {
 public:
  /// `tap` (may be null) gets the byte stream (the recorder); `saved`: installation
  /// constants an earlier run learned; `learned` (may be null) receives new ones.
  Pipeline(const PipelineOptions& options, MessageSink& sink, PipelineStats& stats, LiveSummary& summary,
           ByteSink* tap = nullptr, const InstallationCalibration* saved = nullptr,
           InstallationSink* learned = nullptr);
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Where the transport hands its bytes (InputStage::feed).
  InputStage& input() { return input_; }

  /// Link changes, in order with the data.
  void link_up(std::string_view description);
  void link_down(std::string_view reason);
  void link_note(const LinkNote& note);
  void link_note(LinkChange change, std::string_view text);
  /// A host-timed reed edge (gpio / modem), spliced into the stream.
  void host_edge(const reed::HostEdge& edge) { input_.host_edge(edge); }

  /// A `status` message now (live: the I/O thread's timer, every publish.status_period_s).
  void status(double now_mono_s, bool configuring) { output_.send_status(now_mono_s, configuring); }
  /// End of the input (replay's end of file): the decoder decodes what it still holds.
  void finish_input() { input_.finish_input(); }
  /// Stop: the engine emits what it still holds.
  void finish() { core_.finish(); }

  /// The configured link, named in `status` until it comes up ("tcp:127.0.0.1:4001").
  void describe_link(std::string_view transport) { output_.describe_link(transport); }
  void set_raw_wanted(bool wanted) { core_.set_raw_wanted(wanted); }
  void daemon_event(std::string_view event, std::string_view detail) { output_.daemon_event(event, detail); }
  void check_overflow() { output_.check_overflow(); }
  std::string status_text() const { return output_.status_text(); }

  InstallationCalibration installation() const { return core_.installation(); }
  std::uint64_t imu_messages() const { return output_.imu_messages(); }

 private:
  HostClock clock_;  ///< read by the input stage (arrivals, edges), stamped by the core
  InputStage input_;
  CoreStage core_;
  OutputStage output_;
};

}  // namespace rimu::pipeline
