#pragma once
// The core stage: InputEvents → RmEngine → OutputEvents. Plain object (the daemon's I/O
// thread and `rimud --replay` call it directly).
//
// - imu outputs get the next seq (assigned here, so a drop further on shows as a gap) and
//   host_time = t + the UNIX−device offset of the latest sample that carried one;
// - every sample, as it came, becomes an ImuRawOut (stream `imu_raw`, its own seq) while
//   set_raw_wanted(true) — off, a sample costs one relaxed load and a counter;
// - CountersIn becomes a StatusOut with the engine's status;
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
#include <atomic>
#include <cstdint>
#include <memory>

#include "core/rm/rm_engine.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"

namespace rimu::pipeline {

/// Receives the stage's events (the output pump, or a test's vector).
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  /// False when the event had to be dropped (a full queue).
  virtual bool push(const OutputEvent& event) = 0;
};

/// Where learned installation constants go (the daemon's CalibrationStore), called on
/// the core stage's thread after an event that teaches them.
class InstallationSink {
 public:
  virtual ~InstallationSink() = default;
  virtual void on_installation(const InstallationCalibration& c) = 0;
};

class CoreStage final : private RmSink {
 public:
  /// `saved`: constants an earlier run learned (already validated), applied from the start
  /// and carried over when the engine restarts; `learned` receives new ones (may be null).
  CoreStage(const RmOptions& options, OutputSink& sink, PipelineStats& stats,
            const InstallationCalibration* saved = nullptr, InstallationSink* learned = nullptr);
  ~CoreStage() override;
  CoreStage(const CoreStage&) = delete;
  CoreStage& operator=(const CoreStage&) = delete;

  void handle(const InputEvent& event);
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
  std::uint64_t next_seq() const { return seq_; }

  /// Whether to hand on every sample as an ImuRawOut (someone receives `imu_raw`); may be
  /// called from any thread (the publisher's, when subscriptions change).
  void set_raw_wanted(bool wanted) { raw_wanted_.store(wanted, std::memory_order_relaxed); }

 private:
  /// Edges held with a sample that went back, at most.
  static constexpr std::size_t max_held_edges = 8;

  void on_output(const Output& out) override;
  void on_event(const RmEvent& ev) override;
  void push(const OutputEvent& e);
  void sample(const SampleIn& in);
  void raw(const SampleIn& in);
  void feed(const SampleIn& in);
  void edge(const ReedEdge& e);
  void restart(double t, const char* how);
  /// The held sample (and its edges): a restart, or out of order for the old engine.
  void resolve(bool restart);

  RmOptions options_;
  OutputSink& sink_;
  PipelineStats& stats_;
  std::unique_ptr<RmEngine> engine_;
  RmCounters carried_;  ///< the counters of the engines restarts replaced
  InstallationSink* learned_ = nullptr;
  std::uint64_t seq_ = 0;
  std::uint64_t raw_seq_ = 0;
  std::atomic<bool> raw_wanted_{false};
  double unix_offset_ = 0.0;
  bool has_time_map_ = false;
  double last_t_ = 0.0;
  bool have_t_ = false;
  bool after_link_up_ = false;
  bool fresh_engine_ = false;  ///< restarted, no edge yet
  bool holding_ = false;       ///< held_: a sample that went back, waiting for the next
  SampleIn held_;
  std::array<ReedEdge, max_held_edges> held_edges_{};
  std::size_t held_edge_count_ = 0;
};

}  // namespace rimu::pipeline
