#include "daemon/output_pump.hpp"

#include <fmt/format.h>
#include <time.h>

#include <cmath>
#include <vector>

namespace rimu {

namespace {

/// Seconds without a sample after which `status` says no_data.
constexpr double no_data_after_s = 2.0;

std::string dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

double unix_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace

OutputPump::OutputPump(publish::Publisher& publisher, pipeline::PipelineStats& stats, LiveSummary& summary,
                       std::string transport)
    : publisher_(publisher), stats_(stats), summary_(summary) {
  link_.transport = std::move(transport);
}

void OutputPump::handle(const pipeline::OutputEvent& event) {
  if (const auto* o = std::get_if<pipeline::ImuOut>(&event)) {
    ++imu_count_;
    last_t_ = o->out.t;
    if (publisher_.has_receivers(publish::Stream::imu)) {
      const std::string_view text =
          imu_.format(o->out, o->seq, o->has_host_time ? std::optional<double>(o->host_time) : std::nullopt);
      publisher_.send(publish::Stream::imu, text);
    }
    summary_.imu_messages.store(imu_count_, std::memory_order_relaxed);
  } else if (const auto* e = std::get_if<pipeline::EventOut>(&event)) {
    if (e->has_rm) {
      publisher_.send(publish::Stream::event, dump(event_message(e->rm)));
    } else {
      send_event(e->t, e->event.view(), e->detail.view());
    }
  } else if (const auto* s = std::get_if<pipeline::StatusOut>(&event)) {
    last_status_ = *s;
    const std::string text = render_status();
    publisher_.send(publish::Stream::status, text);
  } else if (const auto* l = std::get_if<pipeline::LinkOut>(&event)) {
    on_link(*l);
  }
}

void OutputPump::send_event(double t, std::string_view event, std::string_view detail) {
  publisher_.send(publish::Stream::event, dump(event_message(t, event, detail)));
}

void OutputPump::daemon_event(std::string_view event, std::string_view detail) { send_event(last_t_, event, detail); }

std::string OutputPump::render_status() const {
  const pipeline::StatusOut& s = last_status_;
  PipelineCounters pc = stats_.snapshot();
  pc.subscribers = publisher_.subscribers();
  pc.published = publisher_.send_counters().sent;
  pc.send_errors = publisher_.send_counters().send_errors;
  const pipeline::CountersIn& in = s.input;
  nlohmann::json j = status_report(s.t, s.rm, in.frames, in.stream, pc, link_);
  const bool no_data = !in.link_up || in.since_sample_s < 0 || in.since_sample_s > no_data_after_s;
  if (in.configuring) {
    j["state"] = "configuring";
  } else if (no_data) {
    j["state"] = "no_data";
  }
  if (in.since_sample_s < 0) j.erase("t");
  j["host_time"] = unix_now();
  nlohmann::json& c = j["counters"];
  c["input_drops"] = pc.input_drops;
  c["output_drops"] = pc.output_drops;
  c["record_errors"] = pipeline::PipelineStats::get(stats_.record_errors);
  const publish::ControlCounters& cc = publisher_.control_counters();
  c["requests"] = cc.requests;
  c["request_errors"] = cc.errors;
  c["errors_suppressed"] = cc.errors_suppressed;
  c["refused_sources"] = cc.refused_sources;
  c["imu_messages"] = imu_count_;
  if (in.host_edges > 0 || in.host_edges_dropped > 0) {
    c["host_edges"] = in.host_edges;
    c["host_edges_dropped"] = in.host_edges_dropped;
  }
  summary_.state.store(in.since_sample_s < 0 ? -1 : static_cast<int>(s.rm.state), std::memory_order_relaxed);
  summary_.subscribers.store(pc.subscribers, std::memory_order_relaxed);
  return dump(j);
}

void OutputPump::on_link(const pipeline::LinkOut& l) {
  const std::string text(l.link.text.view());
  switch (l.link.change) {
    case pipeline::LinkChange::up:
      link_.transport = text;
      link_.connected = true;
      summary_.link_up.store(true, std::memory_order_relaxed);
      send_event(l.t, "link_up", text);
      break;
    case pipeline::LinkChange::down:
      link_.connected = false;
      link_.last_error = text;
      summary_.link_up.store(false, std::memory_order_relaxed);
      summary_.configuring.store(false, std::memory_order_relaxed);
      send_event(l.t, "link_down", text);
      break;
    case pipeline::LinkChange::configuring:
      summary_.configuring.store(true, std::memory_order_relaxed);
      send_event(l.t, "configuring", text);
      break;
    case pipeline::LinkChange::configured:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.device_id = std::string(l.link.device_id.view());
      link_.product_code = std::string(l.link.product_code.view());
      link_.firmware = std::string(l.link.firmware.view());
      send_event(l.t, "configured", text);
      break;
    case pipeline::LinkChange::configure_failed:
      summary_.configuring.store(false, std::memory_order_relaxed);
      link_.last_error = text;
      send_event(l.t, "configure_failed", text);
      break;
  }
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
