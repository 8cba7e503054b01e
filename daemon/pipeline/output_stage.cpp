#include "daemon/pipeline/output_stage.hpp"

#include <fmt/format.h>

#include "daemon/pipeline/core_stage.hpp"
#include "daemon/pipeline/host_clock.hpp"
#include "daemon/pipeline/input_stage.hpp"

namespace rimu::pipeline {

namespace {

std::string dump_json(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

OutputStage::OutputStage(MessageSink& sink, Upstream upstream, PipelineStats& stats, LiveSummary& summary,
                         OutputStageOptions options, InstallationSink* learned)
    : sink_(sink), up_(upstream), stats_(stats), summary_(summary), options_(std::move(options)), learned_(learned) {
  link_.transport = options_.transport;
}

void OutputStage::on_output(const Output& out) {
  const std::uint64_t seq = imu_count_++;
  last_t_ = to_seconds(out.t_ns);
  if (sink_.has_receivers(publish::Stream::imu)) {
    const std::optional<double> offset = up_.core.unix_offset();
    sink_.send(publish::Stream::imu, imu_.format(out, seq, offset ? std::optional<double>(last_t_ + *offset) : std::nullopt));
  }
  summary_.imu_messages.store(imu_count_, std::memory_order_relaxed);
}

void OutputStage::on_event(const RmEvent& ev) {
  sink_.send(publish::Stream::event, dump_json(event_message(ev)));
  if (learned_ && teaches_installation(ev.kind)) learned_->on_installation(up_.core.installation());
}

void OutputStage::raw(const ImuSample& sample, std::uint64_t seq, std::optional<double> host_time) {
  if (sink_.has_receivers(publish::Stream::imu_raw)) sink_.send(publish::Stream::imu_raw, raw_.format(sample, seq, host_time));
}

void OutputStage::event(double t, std::string_view event, std::string_view detail) {
  sink_.send(publish::Stream::event, dump_json(event_message(t, event, detail)));
}

void OutputStage::daemon_event(std::string_view event, std::string_view detail) {
  OutputStage::event(last_t_, event, detail);
}

void OutputStage::send_status(double now_mono_s, bool configuring) {
  StatusOut& s = last_status_;
  s.t = up_.core.last_t().value_or(0.0);
  s.rm = up_.core.status();
  s.input = up_.input.counters();
  s.input.configuring = configuring;
  s.input.since_sample_s = up_.clock.since_sample_s(now_mono_s);
  sink_.send(publish::Stream::status, status_text());
}

std::string OutputStage::status_text() const {
  const StatusOut& s = last_status_;
  const CountersIn& in = s.input;
  StatusFacts f;
  f.t = s.t;
  f.rm = s.rm;
  f.frames = in.frames;
  f.stream = in.stream;
  f.link_up = in.link_up;
  f.configuring = in.configuring;
  f.since_sample_s = in.since_sample_s;
  f.host_edges = in.host_edges;
  f.host_edges_dropped = in.host_edges_dropped;
  f.pipeline = stats_.snapshot();
  f.link = link_;
  sink_.add_status_facts(f);
  if (f.service) {
    f.service->record_errors = PipelineStats::get(stats_.record_errors);
    f.service->imu_messages = imu_count_;
  }
  summary_.state.store(in.since_sample_s < 0 ? -1 : static_cast<int>(s.rm.state), std::memory_order_relaxed);
  summary_.subscribers.store(f.pipeline.subscribers, std::memory_order_relaxed);
  return dump_json(status_message(f));
}

void OutputStage::link(const LinkNote& note, double t) {
  switch (note.change) {
    case LinkChange::up:
      link_.transport = note.text;
      link_.connected = true;
      summary_.link_up.store(true, std::memory_order_relaxed);
      break;
    case LinkChange::down:
      link_.connected = false;
      link_.last_error = note.text;
      summary_.link_up.store(false, std::memory_order_relaxed);
      summary_.configuring.store(false, std::memory_order_relaxed);
      break;
    case LinkChange::configuring:
      summary_.configuring.store(true, std::memory_order_relaxed);
      break;
    case LinkChange::configured:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.device_id = note.device_id;
      link_.product_code = note.product_code;
      link_.firmware = note.firmware;
      break;
    case LinkChange::configure_failed:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.last_error = note.text;
      break;
  }
  if (options_.link_events) event(t, to_string(note.change), note.text);
}

void OutputStage::check_overflow() {
  const PipelineCounters now = stats_.snapshot();
  if (now.record_drops > last_drops_.record_drops) {
    daemon_event("overflow", fmt::format("recorder queue full: {} chunks lost", now.record_drops - last_drops_.record_drops));
  }
  last_drops_ = now;
}

}  // namespace rimu::pipeline
