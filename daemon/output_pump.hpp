#pragma once
// The output stage: each OutputEvent of the core stage becomes its message (imu formatted
// once into a reused buffer, the rarer ones through nlohmann::json) and goes to a
// MessageSink — the Publisher's fan-out in the live daemon (on the publisher thread, fed
// from the output queue), a JSON-lines file in `rimud --replay` (called directly by the
// core stage, one thread). Keeps what `status` needs that the core does not know (link,
// pipeline counters; the sink adds subscribers) and raises the daemon's own events
// (link_up/link_down, configured, overflow, reload results).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "daemon/live_summary.hpp"
#include "daemon/message_format.hpp"
#include "daemon/message_sink.hpp"
#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"

namespace rimu {

struct OutputPumpOptions {
  /// Describes the configured link until it comes up ("tcp:127.0.0.1:4001").
  std::string transport;
  /// Link changes become events (link_up, link_down, configuring, …). Replay: false — the
  /// file is one link that a recording holds no changes of.
  bool link_events = true;
};

class OutputPump final : public pipeline::OutputSink {
 public:
  OutputPump(MessageSink& sink, pipeline::PipelineStats& stats, LiveSummary& summary, OutputPumpOptions options);

  /// One event from the core stage (the output queue, or the core stage directly).
  void handle(const pipeline::OutputEvent& event);
  /// pipeline::OutputSink: the core stage plugged in directly (never refuses).
  bool push(const pipeline::OutputEvent& event) override {
    handle(event);
    return true;
  }

  /// An event of the daemon itself (reload results, state directory …), sent at once.
  void daemon_event(std::string_view event, std::string_view detail);

  /// Raises an `overflow` event when a queue dropped since the last call (call ~1/s).
  void check_overflow();

  /// The current `status` message (for `status` requests): the latest facts from the
  /// pipeline with this thread's counters as of now.
  std::string status_text() const;

  std::uint64_t imu_messages() const { return imu_count_; }

 private:
  void send_event(double t, std::string_view event, std::string_view detail);
  void on_link(const pipeline::LinkOut& l);

  MessageSink& sink_;
  pipeline::PipelineStats& stats_;
  LiveSummary& summary_;
  OutputPumpOptions options_;
  ImuFormatter imu_;
  ImuRawFormatter raw_;
  LinkInfo link_;
  pipeline::StatusOut last_status_;
  double last_t_ = NAN;
  std::uint64_t imu_count_ = 0;
  PipelineCounters last_drops_;
};

}  // namespace rimu
