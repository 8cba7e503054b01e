#include "daemon/pipeline/core_stage.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace rimu::pipeline {

const char* to_string(LinkChange c) {
  switch (c) {
    case LinkChange::up: return "link_up";
    case LinkChange::down: return "link_down";
    case LinkChange::configuring: return "configuring";
    case LinkChange::configured: return "configured";
    case LinkChange::configure_failed: return "configure_failed";
  }
  return "?";
}

CoreStage::CoreStage(const RmOptions& options, OutputSink& sink, PipelineStats& stats,
                     const InstallationCalibration* saved, InstallationSink* learned)
    : options_(options), sink_(sink), stats_(stats), engine_(std::make_unique<RmEngine>(options, saved)),
      learned_(learned) {}

CoreStage::~CoreStage() = default;

void CoreStage::push(const OutputEvent& e) {
  if (!sink_.push(e)) PipelineStats::add(stats_.output_drops);
}

void CoreStage::handle(const InputEvent& event) {
  if (const auto* s = std::get_if<SampleIn>(&event)) {
    sample(*s);
  } else if (const auto* e = std::get_if<EdgeIn>(&event)) {
    engine_->push_edge(e->edge, *this);
  } else if (const auto* c = std::get_if<CountersIn>(&event)) {
    StatusOut st;
    st.t = have_t_ ? last_t_ : 0.0;
    st.rm = engine_->status();
    st.input = *c;
    push(st);
  } else if (const auto* l = std::get_if<LinkIn>(&event)) {
    if (l->change == LinkChange::up) after_link_up_ = true;
    LinkOut out;
    out.link = *l;
    out.t = have_t_ ? last_t_ : NAN;
    push(out);
  }
}

void CoreStage::sample(const SampleIn& in) {
  if (after_link_up_) {
    after_link_up_ = false;
    if (have_t_ && in.sample.t < last_t_) {
      engine_->finish(*this);
      EventOut ev;
      ev.t = in.sample.t;
      ev.event = "stream_restarted";
      ev.detail = fmt::format("device time went back from {:.4f} s to {:.4f} s on the new link: RM restarted",
                              last_t_, in.sample.t);
      push(ev);
      const InstallationCalibration known = engine_->installation();  // what the installation taught so far
      engine_ = std::make_unique<RmEngine>(options_, &known);
    }
  }
  if (in.has_time_map) {
    unix_offset_ = in.unix_offset;
    has_time_map_ = true;
  }
  last_t_ = in.sample.t;
  have_t_ = true;
  engine_->push_sample(in.sample, *this);
  PipelineStats::add(stats_.samples_in);
  stats_.last_sample_ns.store(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count(),
      std::memory_order_relaxed);
}

void CoreStage::finish() { engine_->finish(*this); }

void CoreStage::on_output(const Output& out) {
  ImuOut o;
  o.out = out;
  o.seq = seq_++;
  if (has_time_map_) {
    o.host_time = out.t + unix_offset_;
    o.has_host_time = true;
  }
  push(o);
}

void CoreStage::on_event(const RmEvent& ev) {
  EventOut e;
  e.t = ev.t;
  e.has_rm = true;
  e.rm = ev;
  push(e);
  if (learned_ && teaches_installation(ev.kind)) learned_->on_installation(engine_->installation());
}

}  // namespace rimu::pipeline
