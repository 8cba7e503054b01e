#pragma once
// The publisher thread's consumer of the output queue: each OutputEvent becomes its
// message (imu formatted once into a reused buffer, the rarer ones through
// nlohmann::json) and goes to the Publisher's fan-out. Keeps what `status` needs that
// the core does not know (link, pipeline counters, subscribers) and raises the daemon's
// own events (link_up/link_down, configured, overflow, reload results).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "daemon/live_summary.hpp"
#include "daemon/message_format.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"
#include "daemon/publish/publisher.hpp"
#include "daemon/status_report.hpp"

namespace rimu {

class OutputPump {
 public:
  /// `transport` describes the configured link until it comes up ("tcp:127.0.0.1:4001").
  OutputPump(publish::Publisher& publisher, pipeline::PipelineStats& stats, LiveSummary& summary,
             std::string transport);

  /// One event from the output queue.
  void handle(const pipeline::OutputEvent& event);

  /// An event of the daemon itself (reload results …), sent at once.
  void daemon_event(std::string_view event, std::string_view detail);

  /// Raises an `overflow` event when a queue dropped since the last call (call ~1/s).
  void check_overflow();

  /// The current `status` message (for `status` requests): the latest facts from the
  /// pipeline with this thread's counters as of now.
  std::string status_text() const { return render_status(); }

 private:
  void send_event(double t, std::string_view event, std::string_view detail);
  std::string render_status() const;
  void on_link(const pipeline::LinkOut& l);

  publish::Publisher& publisher_;
  pipeline::PipelineStats& stats_;
  LiveSummary& summary_;
  ImuFormatter imu_;
  LinkInfo link_;
  pipeline::StatusOut last_status_;
  double last_t_ = NAN;
  std::uint64_t imu_count_ = 0;
  PipelineCounters last_drops_;
};

}  // namespace rimu
