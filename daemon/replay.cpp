#include "daemon/replay.hpp"

#include <cmath>
#include <vector>

#include "core/rm/rm_engine.hpp"
#include "daemon/calibration_store.hpp"
#include "daemon/message_format.hpp"
#include "daemon/status_report.hpp"

namespace rimu {
namespace {

/// The single-threaded wiring: decoder sink → engine → JSON lines.
class ReplayWiring final : public xbus::StreamSink, public RmSink {
 public:
  ReplayWiring(std::FILE* out, const std::string& source, const ReplayOptions& o,
               const std::optional<InstallationCalibration>& saved)
      : out_(out), options_(o), decoder_(*this, o.stream), engine_(o.rm, saved ? &*saved : nullptr),
        store_(o.state_dir) {
    link_.transport = "file:" + source;
    link_.connected = true;
  }

  void feed(std::span<const std::uint8_t> bytes) { decoder_.feed(bytes); }

  void finish() {
    decoder_.finish();
    engine_.finish(*this);
    write_status(last_t_);
    save();
  }

  /// A line for the state directory's news (no device time yet: no "t").
  void state_event(const char* name, const std::string& detail) {
    write_line(event_message(NAN, name, detail).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  const ReplayResult& result() const { return result_; }

  // xbus::StreamSink
  void on_sample(const ImuSample& s) override {
    ++result_.samples;
    last_t_ = s.t;
    engine_.push_sample(s, *this);
    if (options_.status_period_s > 0.0) {
      if (!std::isfinite(next_status_t_)) next_status_t_ = s.t + options_.status_period_s;
      if (s.t >= next_status_t_) {
        write_status(s.t);
        next_status_t_ += options_.status_period_s * std::floor((s.t - next_status_t_) / options_.status_period_s + 1.0);
      }
    }
  }
  void on_edge(const ReedEdge& e) override { engine_.push_edge(e, *this); }

  // RmSink
  void on_output(const Output& out) override {
    ++result_.outputs;
    write_line(imu_.format(out, seq_++));
  }
  void on_event(const RmEvent& ev) override {
    write_line(event_message(ev).dump());
    if (teaches_installation(ev.kind)) save();
  }

 private:
  void write_status(double t) {
    write_line(status_report(t, engine_.status(), decoder_.frame_counters(), decoder_.counters(),
                             pipeline_, link_)
                   .dump());
  }
  void save() {
    const std::string err = store_.save(engine_.installation());
    if (!err.empty() && err != last_save_error_) {
      std::fprintf(stderr, "rimud: state: %s (learned constants not saved)\n", err.c_str());
      last_save_error_ = err;
    }
  }
  void write_line(std::string_view line) {
    std::fwrite(line.data(), 1, line.size(), out_);
    std::fputc('\n', out_);
    ++result_.messages;
  }

  std::FILE* out_;
  ReplayOptions options_;
  xbus::StreamDecoder decoder_;
  RmEngine engine_;
  ImuFormatter imu_;
  PipelineCounters pipeline_;
  LinkInfo link_;
  ReplayResult result_;
  std::uint64_t seq_ = 0;
  double last_t_ = 0.0;
  double next_status_t_ = NAN;
  CalibrationStore store_;
  std::string last_save_error_;
};

}  // namespace

ReplayResult replay(std::FILE* in, std::FILE* out, const std::string& source_name,
                    const ReplayOptions& options) {
  const CalibrationStore store(options.state_dir);
  std::string report;
  const std::optional<InstallationCalibration> saved = store.load(options.rm.magnets, report);
  ReplayWiring wiring(out, source_name, options, saved);
  if (!report.empty()) {
    std::fprintf(stderr, "rimud: state: %s\n", report.c_str());
    wiring.state_event(saved ? "calibration_loaded" : "calibration_rejected", report);
  }
  std::vector<std::uint8_t> buf(1 << 20);
  std::uint64_t bytes = 0;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), in);
    if (n == 0) break;
    bytes += n;
    wiring.feed(std::span<const std::uint8_t>(buf.data(), n));
  }
  wiring.finish();
  ReplayResult r = wiring.result();
  r.bytes = bytes;
  return r;
}

}  // namespace rimu
