#include "daemon/output_pump.hpp"

#include <fmt/format.h>

#include <vector>

namespace rimu {

namespace {

std::string dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

}  // namespace

OutputPump::OutputPump(MessageSink& sink, pipeline::PipelineStats& stats, LiveSummary& summary,
                       OutputPumpOptions options)
    : sink_(sink), stats_(stats), summary_(summary), options_(std::move(options)) {
  link_.transport = options_.transport;
}

void OutputPump::handle(const pipeline::OutputEvent& event) {
  if (const auto* o = std::get_if<pipeline::ImuOut>(&event)) {
    ++imu_count_;
    last_t_ = o->out.t;
    if (sink_.has_receivers(publish::Stream::imu)) {
      const std::string_view text =
          imu_.format(o->out, o->seq, o->has_host_time ? std::optional<double>(o->host_time) : std::nullopt);
      sink_.send(publish::Stream::imu, text);
    }
    summary_.imu_messages.store(imu_count_, std::memory_order_relaxed);
  } else if (const auto* r = std::get_if<pipeline::ImuRawOut>(&event)) {
    if (sink_.has_receivers(publish::Stream::imu_raw)) {
      sink_.send(publish::Stream::imu_raw,
                 raw_.format(r->sample, r->seq, r->has_host_time ? std::optional<double>(r->host_time) : std::nullopt));
    }
  } else if (const auto* e = std::get_if<pipeline::EventOut>(&event)) {
    if (e->has_rm) {
      sink_.send(publish::Stream::event, dump(event_message(e->rm)));
    } else {
      send_event(e->t, e->event.view(), e->detail.view());
    }
  } else if (const auto* s = std::get_if<pipeline::StatusOut>(&event)) {
    last_status_ = *s;
    sink_.send(publish::Stream::status, status_text());
  } else if (const auto* l = std::get_if<pipeline::LinkOut>(&event)) {
    on_link(*l);
  }
}

void OutputPump::send_event(double t, std::string_view event, std::string_view detail) {
  sink_.send(publish::Stream::event, dump(event_message(t, event, detail)));
}

void OutputPump::daemon_event(std::string_view event, std::string_view detail) { send_event(last_t_, event, detail); }

std::string OutputPump::status_text() const {
  const pipeline::StatusOut& s = last_status_;
  const pipeline::CountersIn& in = s.input;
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
    f.service->record_errors = pipeline::PipelineStats::get(stats_.record_errors);
    f.service->imu_messages = imu_count_;
  }
  summary_.state.store(in.since_sample_s < 0 ? -1 : static_cast<int>(s.rm.state), std::memory_order_relaxed);
  summary_.subscribers.store(f.pipeline.subscribers, std::memory_order_relaxed);
  return dump(status_message(f));
}

void OutputPump::on_link(const pipeline::LinkOut& l) {
  const std::string text(l.link.text.view());
  const char* event = pipeline::to_string(l.link.change);
  switch (l.link.change) {
    case pipeline::LinkChange::up:
      link_.transport = text;
      link_.connected = true;
      summary_.link_up.store(true, std::memory_order_relaxed);
      break;
    case pipeline::LinkChange::down:
      link_.connected = false;
      link_.last_error = text;
      summary_.link_up.store(false, std::memory_order_relaxed);
      summary_.configuring.store(false, std::memory_order_relaxed);
      break;
    case pipeline::LinkChange::configuring:
      summary_.configuring.store(true, std::memory_order_relaxed);
      break;
    case pipeline::LinkChange::configured:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.device_id = std::string(l.link.device_id.view());
      link_.product_code = std::string(l.link.product_code.view());
      link_.firmware = std::string(l.link.firmware.view());
      break;
    case pipeline::LinkChange::configure_failed:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.last_error = text;
      break;
  }
  if (options_.link_events) send_event(l.t, event, text);
}

void OutputPump::check_overflow() {
  const PipelineCounters now = stats_.snapshot();
  std::vector<std::string> parts;
  if (now.input_drops > last_drops_.input_drops)
    parts.push_back(fmt::format("input queue full: {} dropped", now.input_drops - last_drops_.input_drops));
  if (now.output_drops > last_drops_.output_drops)
    parts.push_back(fmt::format("output queue full: {} dropped", now.output_drops - last_drops_.output_drops));
  if (now.record_drops > last_drops_.record_drops)
    parts.push_back(fmt::format("recorder queue full: {} chunks lost", now.record_drops - last_drops_.record_drops));
  last_drops_ = now;
  if (parts.empty()) return;
  std::string detail;
  for (const std::string& p : parts) detail += (detail.empty() ? "" : "; ") + p;
  send_event(last_t_, "overflow", detail);
}

}  // namespace rimu
