#pragma once
// The core thread's stage: InputEvents → RmEngine → OutputEvents. Plain object (the
// thread around it is only wiring).
//
// - imu outputs get the next seq (assigned here, so a drop further on shows as a gap) and
//   host_time = t + the UNIX−device offset of the latest sample that carried one;
// - CountersIn becomes a StatusOut with the engine's status;
// - link changes pass through in order; after a link comes up, a first sample *older*
//   than the last one means the device restarted (its clock started over): the engine is
//   finished and started afresh, with a `stream_restarted` event.
#include <cstdint>
#include <memory>

#include "core/rm/rm_engine.hpp"
#include "daemon/pipeline/pipeline_events.hpp"
#include "daemon/pipeline/pipeline_stats.hpp"

namespace rimu::pipeline {

/// Receives the stage's events (the output queue, or a test's vector).
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  /// False when the event had to be dropped (queue full).
  virtual bool push(const OutputEvent& event) = 0;
};

/// Where learned installation constants go (the daemon's CalibrationStore), called on
/// the core thread after an event that teaches them.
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

  const RmStatus& status() const { return engine_->status(); }
  std::uint64_t next_seq() const { return seq_; }

 private:
  void on_output(const Output& out) override;
  void on_event(const RmEvent& ev) override;
  void push(const OutputEvent& e);
  void sample(const SampleIn& in);

  RmOptions options_;
  OutputSink& sink_;
  PipelineStats& stats_;
  std::unique_ptr<RmEngine> engine_;
  InstallationSink* learned_ = nullptr;
  std::uint64_t seq_ = 0;
  double unix_offset_ = 0.0;
  bool has_time_map_ = false;
  double last_t_ = 0.0;
  bool have_t_ = false;
  bool after_link_up_ = false;
};

}  // namespace rimu::pipeline
