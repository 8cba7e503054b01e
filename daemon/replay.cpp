#include "daemon/replay.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include "daemon/calibration_store.hpp"
#include "daemon/jsonl_sink.hpp"
#include "daemon/live_summary.hpp"
#include "daemon/output_pump.hpp"
#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/input_stage.hpp"

namespace rimu {
namespace {

/// Saves learned constants to the state directory (like the live daemon's), each new
/// failure said once on stderr.
class StateSaver final : public pipeline::InstallationSink {
 public:
  explicit StateSaver(const CalibrationStore& store) : store_(store) {}
  void on_installation(const InstallationCalibration& c) override {
    const std::string err = store_.save(c);
    if (!err.empty() && err != last_error_) {
      std::fprintf(stderr, "rimud: state: %s (learned constants not saved)\n", err.c_str());
      last_error_ = err;
    }
  }

 private:
  const CalibrationStore& store_;
  std::string last_error_;
};

/// The input stage's sink: the core stage, called at once. Paces `status` by device time:
/// after each sample past the next status time, the input stage's counters go in too
/// (they come back out of the core stage as `status`, after that sample's outputs).
class CoreFeed final : public pipeline::InputSink {
 public:
  CoreFeed(pipeline::CoreStage& core, double status_period_s) : core_(core), period_(status_period_s) {}
  void attach(pipeline::InputStage& stage) { stage_ = &stage; }

  bool push(const pipeline::InputEvent& e) override {
    core_.handle(e);
    if (const auto* s = std::get_if<pipeline::SampleIn>(&e)) {
      ++samples_;
      if (period_ > 0.0) {
        const double t = s->sample.t;
        // Device time that went back before the last status (a device restart) paces afresh:
        // else no status would come until the new run caught up with the old one's time.
        if (!std::isfinite(next_status_t_) || t < next_status_t_ - period_) next_status_t_ = t + period_;
        if (t >= next_status_t_) {
          status();
          next_status_t_ += period_ * std::floor((t - next_status_t_) / period_ + 1.0);
        }
      }
    }
    return true;
  }
  /// A `status` now (no host clock: "since the last sample" is 0 once there was one).
  void status() { stage_->publish_counters(0.0, false); }
  std::uint64_t samples() const { return samples_; }

 private:
  pipeline::CoreStage& core_;
  pipeline::InputStage* stage_ = nullptr;
  double period_;
  double next_status_t_ = NAN;
  std::uint64_t samples_ = 0;
};

}  // namespace

ReplayResult replay(std::FILE* in, std::FILE* out, const std::string& source_name,
                    const ReplayOptions& options) {
  const CalibrationStore store(options.state_dir);
  std::string report;
  const std::optional<InstallationCalibration> saved = store.load(options.rm.magnets, report);

  JsonlSink jsonl(out, options.raw);
  pipeline::PipelineStats stats;
  LiveSummary summary;
  OutputPumpOptions po;
  po.link_events = false;
  OutputPump pump(jsonl, stats, summary, po);
  StateSaver saver(store);
  pipeline::CoreStage core(options.rm, pump, stats, saved ? &*saved : nullptr, &saver);
  core.set_raw_wanted(options.raw);
  CoreFeed feed(core, options.status_period_s);
  pipeline::InputStageOptions io;
  io.stream = options.stream;
  io.host_clock = false;
  pipeline::InputStage stage(io, feed, stats, nullptr);
  feed.attach(stage);

  if (!report.empty()) {
    std::fprintf(stderr, "rimud: state: %s\n", report.c_str());
    pump.daemon_event(saved ? "calibration_loaded" : "calibration_rejected", report);
  }
  stage.link_up("file:" + source_name);
  std::vector<std::uint8_t> buf(1 << 20);
  std::uint64_t bytes = 0;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), in);
    if (n == 0) break;
    bytes += n;
    stage.feed(std::span<const std::uint8_t>(buf.data(), n), pipeline::ArrivalTime{});
  }
  stage.finish_input();
  core.finish();
  feed.status();
  saver.on_installation(core.installation());

  ReplayResult r;
  r.bytes = bytes;
  r.samples = feed.samples();
  r.outputs = pump.imu_messages();
  r.messages = jsonl.lines();
  return r;
}

}  // namespace rimu
