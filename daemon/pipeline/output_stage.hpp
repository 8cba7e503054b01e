#pragma once
// The output stage: what the engine and the core stage produce becomes its message (imu
// formatted once into a reused buffer, the rarer ones through nlohmann::json) and goes to
// the MessageSink — the Publisher's fan-out in the live daemon, a JSON-lines file in
// `rimud --replay`. It is the engine's RmSink. It gathers what `status` needs from the
// stages before it (input counters, host clock, the engine's status), keeps what the core
// does not know (the link, the pipeline counters; the sink adds subscribers) and raises the
// daemon's own events (link_up/link_down, configured, overflow, reload results).
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/rm/rm_engine.hpp"
#include "daemon/live_summary.hpp"
#include "daemon/message_format.hpp"
#include "daemon/message_sink.hpp"
#include "daemon/pipeline/installation_sink.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"

namespace rimu::pipeline {

class CoreStage;
class HostClock;
class InputStage;

struct OutputStageOptions {
  /// Describes the configured link until it comes up ("tcp:127.0.0.1:4001").
  std::string transport;
  /// Link changes become events (link_up, link_down, configuring, …). Replay: false — the
  /// file is one link that a recording holds no changes of.
  bool link_events = true;
};

/// The stages before the output stage, read for `status` and host_time.
struct Upstream {
  const InputStage& input;
  const HostClock& clock;
  const CoreStage& core;
};

class OutputStage final : public RmSink {
 public:
  /// `learned` (may be null) receives the installation constants after an event that
  /// teaches them.
  OutputStage(MessageSink& sink, Upstream upstream, PipelineStats& stats, LiveSummary& summary,
              OutputStageOptions options, InstallationSink* learned = nullptr);

  // RmSink: imu outputs get the next seq and host_time = t + the core's latest offset.
  void on_output(const Output& out) override;
  void on_event(const RmEvent& ev) override;

  /// One device sample as reported (`imu_raw`), `seq` counting every sample.
  void raw(const ImuSample& sample, std::uint64_t seq, std::optional<double> host_time);
  /// An event of the core stage itself (stream_restarted).
  void event(double t, std::string_view event, std::string_view detail);
  /// A link change at device time `t` (NaN: no sample yet).
  void link(const LinkNote& note, double t);
  /// A `status` message now: the stages' facts as of `now_mono_s` (host clock).
  void send_status(double now_mono_s, bool configuring);

  /// The configured link until it comes up (OutputStageOptions::transport).
  void describe_link(std::string_view transport) {
    if (!link_.connected) link_.transport = transport;
  }

  /// An event of the daemon itself (reload results, state directory …), sent at once.
  void daemon_event(std::string_view event, std::string_view detail);

  /// Raises an `overflow` event when the recorder dropped since the last call (call ~1/s).
  void check_overflow();

  /// The current `status` message (for `status` requests): the facts of the latest status
  /// with the sink's counters as of now.
  std::string status_text() const;

  std::uint64_t imu_messages() const { return imu_count_; }

 private:
  MessageSink& sink_;
  Upstream up_;
  PipelineStats& stats_;
  LiveSummary& summary_;
  OutputStageOptions options_;
  InstallationSink* learned_;
  ImuFormatter imu_;
  ImuRawFormatter raw_;
  LinkInfo link_;
  StatusOut last_status_;
  double last_t_ = NAN;
  std::uint64_t imu_count_ = 0;
  PipelineCounters last_drops_;
};

}  // namespace rimu::pipeline
