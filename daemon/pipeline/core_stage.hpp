#pragma once
// The core stage: the decoder's samples and edges (it is the decoder's StreamSink) →
// RmEngine, whose outputs and events go straight to the output stage (the engine's RmSink).
//
// - each sample is stamped by the host clock; the UNIX−device offset of the latest sample
//   fed that carried one gives the imu messages their host_time (unix_offset());
// - every sample, as it came, goes to the output stage as `imu_raw` (its own seq) while
//   set_raw_wanted(true) — off, a sample costs one branch and a counter;
// - with a status period (`rimud --replay`), a `status` after each sample past the next
//   status time of device time (StatusPacer);
// - link changes pass through in order.
//
// Device restarts. The device's clock starting over shows as device time going back. The
// engine is then finished and started afresh (learned installation constants carried
// over), with a `stream_restarted` event, so output resumes instead of every sample being
// dropped as out of order:
// - after a link came up, at once when its first sample is older than the last one (a
//   reconnect to a device that restarted meanwhile);
// - within one link, when a sample older than the last one is *followed* by a sample that
//   continues from it (not older than it, still older than the last one before the jump).
//   The sample that went back is held until the next sample decides (edges that come
//   meanwhile are held with it, up to a few): a lone sample that went back — a damaged
//   frame — is given to the old engine, which drops it as out of order.
// The second rule is what a recording shows of a live run across a reconnection (the
// recorder keeps the bytes of every link, not where one ended), so `rimud --replay` of a
// recording restarts where the live daemon did, and a device that restarts behind a bridge
// that keeps the link is caught too. Live and replay run this same stage: the same bytes
// give the same messages. After a restart, the first edge's `lost_before` is cleared (the
// fresh engine has lost nothing; a new link's fresh decoder reports none either).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "core/rm/rm_engine.hpp"
#include "daemon/pipeline/host_clock.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"
#include "daemon/pipeline/status_pacer.hpp"
#include "drivers/xbus/stream_decoder.hpp"

namespace rimu::pipeline {

class OutputStage;

class CoreStage final : public xbus::StreamSink {
 public:
  /// `saved`: constants an earlier run learned (already validated), applied from the start
  /// and carried over when the engine restarts. `status_period_s` > 0: a `status` every
  /// that many seconds of device time (replay; live, the I/O thread's timer asks).
  CoreStage(const RmOptions& options, HostClock& clock, OutputStage& output, PipelineStats& stats,
            const InstallationCalibration* saved = nullptr, double status_period_s = 0.0);
  ~CoreStage() override;
  CoreStage(const CoreStage&) = delete;
  CoreStage& operator=(const CoreStage&) = delete;

  // xbus::StreamSink: the decoder hands runs of samples to on_samples (one virtual call a
  // batch), each then taken by the (final, so direct) on_sample.
  void on_sample(const ImuSample& s) override;
  void on_samples(std::span<const ImuSample> samples) override;
  void on_edge(const ReedEdge& e) override;

  /// A link change, in order with the data.
  void link(const LinkNote& note);
  /// End of input (stop): emits what the engine still holds.
  void finish();

  /// The engine's status, its counters summed over the engines a device restart replaced
  /// (like the link counters, summed over links).
  RmStatus status() const {
    RmStatus s = engine_->status();
    s.counters += carried_;
    return s;
  }
  /// What the installation has taught so far (for the state directory).
  InstallationCalibration installation() const { return engine_->installation(); }
  /// Device time of the last sample fed (nullopt: none yet).
  std::optional<double> last_t() const { return have_t_ ? std::optional<double>(to_seconds(last_t_)) : std::nullopt; }
  /// UNIX − device time of the latest sample fed that carried a host-clock mapping.
  std::optional<double> unix_offset() const {
    return has_time_map_ ? std::optional<double>(unix_offset_) : std::nullopt;
  }

  /// Whether to hand on every sample as `imu_raw` (someone receives it).
  void set_raw_wanted(bool wanted) { raw_wanted_ = wanted; }

 private:
  /// Edges held with a sample that went back, at most.
  static constexpr std::size_t max_held_edges = 8;

  void sample(const SampleIn& in);
  void raw(const SampleIn& in);
  void feed(const SampleIn& in);
  void edge(const ReedEdge& e);
  void restart(DeviceNs t, const char* how);
  /// The held sample (and its edges): a restart, or out of order for the old engine.
  void resolve(bool restart);

  RmOptions options_;
  HostClock& clock_;
  OutputStage& output_;
  PipelineStats& stats_;
  std::unique_ptr<RmEngine> engine_;
  RmCounters carried_;  ///< the counters of the engines restarts replaced
  StatusPacer pacer_;
  std::uint64_t raw_seq_ = 0;
  bool raw_wanted_ = false;
  double unix_offset_ = 0.0;
  bool has_time_map_ = false;
  DeviceNs last_t_ = 0;
  bool have_t_ = false;
  bool after_link_up_ = false;
  bool fresh_engine_ = false;  ///< restarted, no edge yet
  bool holding_ = false;       ///< held_: a sample that went back, waiting for the next
  SampleIn held_;
  std::array<ReedEdge, max_held_edges> held_edges_{};
  std::size_t held_edge_count_ = 0;
};

}  // namespace rimu::pipeline
