#include "daemon/replay.hpp"

#include <optional>
#include <vector>

#include "daemon/calibration_store.hpp"
#include "daemon/jsonl_sink.hpp"
#include "daemon/live_summary.hpp"
#include "daemon/pipeline/pipeline.hpp"

namespace rimu {

ReplayResult replay(std::FILE* in, std::FILE* out, const std::string& source_name,
                    const ReplayOptions& options) {
  const CalibrationStore store(options.state_dir);
  std::string report;
  const std::optional<InstallationCalibration> saved = store.load(options.rm.magnets, report);
  CalibrationSaver saver(store, [](const std::string& err) {
    std::fprintf(stderr, "rimud: state: %s (learned constants not saved)\n", err.c_str());
  });

  JsonlSink jsonl(out, options.raw);
  pipeline::PipelineStats stats;
  LiveSummary summary;
  pipeline::PipelineOptions po;
  po.input.stream = options.stream;
  po.host_clock = false;
  po.rm = options.rm;
  po.output.link_events = false;
  po.device_status_period_s = options.status_period_s;
  pipeline::Pipeline p(po, jsonl, stats, summary, nullptr, saved ? &*saved : nullptr, &saver);
  p.set_raw_wanted(options.raw);

  if (!report.empty()) {
    std::fprintf(stderr, "rimud: state: %s\n", report.c_str());
    p.daemon_event(saved ? "calibration_loaded" : "calibration_rejected", report);
  }
  p.link_up("file:" + source_name);
  std::vector<std::uint8_t> buf(1 << 20);
  std::uint64_t bytes = 0;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), in);
    if (n == 0) break;
    bytes += n;
    p.input().feed(std::span<const std::uint8_t>(buf.data(), n), pipeline::ArrivalTime{});
  }
  p.finish_input();
  p.finish();
  p.status(0.0, false);  // the final status (no host clock: "since the last sample" is 0)
  saver.on_installation(p.installation());

  ReplayResult r;
  r.bytes = bytes;
  r.samples = pipeline::PipelineStats::get(stats.samples_in);
  r.outputs = p.imu_messages();
  r.messages = jsonl.lines();
  return r;
}

}  // namespace rimu
