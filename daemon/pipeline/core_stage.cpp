#include "daemon/pipeline/core_stage.hpp"

#include <fmt/format.h>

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
    if (!holding_) {
      edge(e->edge);
    } else {
      if (held_edge_count_ == max_held_edges) resolve(false);  // no sample to decide: a damaged frame's
      if (holding_) {
        held_edges_[held_edge_count_++] = e->edge;
      } else {
        edge(e->edge);
      }
    }
  } else if (const auto* c = std::get_if<CountersIn>(&event)) {
    StatusOut st;
    st.t = have_t_ ? last_t_ : 0.0;
    st.rm = status();
    st.input = *c;
    push(st);
  } else if (const auto* l = std::get_if<LinkIn>(&event)) {
    if (holding_) resolve(false);  // the link ends before anything confirmed it
    if (l->change == LinkChange::up) after_link_up_ = true;
    LinkOut out;
    out.link = *l;
    out.t = have_t_ ? last_t_ : NAN;
    push(out);
  }
}

void CoreStage::raw(const SampleIn& in) {
  const std::uint64_t seq = raw_seq_++;
  if (!raw_wanted_.load(std::memory_order_relaxed)) return;
  ImuRawOut o;
  o.sample = in.sample;
  o.seq = seq;
  if (in.has_time_map) {
    o.host_time = in.sample.t + in.unix_offset;
    o.has_host_time = true;
  }
  push(o);
}

void CoreStage::sample(const SampleIn& in) {
  raw(in);  // as reported, also one the engine will drop as out of order
  if (holding_) {
    // The sample after one that went back decides: does it continue the new time line?
    resolve(in.sample.t >= held_.sample.t && in.sample.t < last_t_);
  }
  if (after_link_up_) {
    after_link_up_ = false;
    if (have_t_ && in.sample.t < last_t_) restart(in.sample.t, "on the new link");
  } else if (have_t_ && in.sample.t < last_t_) {
    holding_ = true;
    held_ = in;
    held_edge_count_ = 0;
    return;
  }
  feed(in);
}

void CoreStage::resolve(bool restarted) {
  holding_ = false;
  if (restarted) {
    restart(held_.sample.t, "and went on from there");
    feed(held_);
  } else {
    engine_->push_sample(held_.sample, *this);  // out of order: the engine drops and counts it
    PipelineStats::bump(stats_.samples_in);
  }
  for (std::size_t i = 0; i < held_edge_count_; ++i) edge(held_edges_[i]);
  held_edge_count_ = 0;
}

void CoreStage::restart(double t, const char* how) {
  engine_->finish(*this);
  EventOut ev;
  ev.t = t;
  ev.event = "stream_restarted";
  ev.detail = fmt::format("device time went back from {:.4f} s to {:.4f} s {}: the device restarted, RM starts afresh",
                          last_t_, t, how);
  push(ev);
  const InstallationCalibration known = engine_->installation();  // what the installation taught so far
  carried_ += engine_->status().counters;
  // The old engine goes before the new one is made: its sample buffer (780 kB at 1 kHz)
  // would otherwise sit beside the new one's, and glibc kept the room of both (the soak's
  // one step of +784 kB RSS at a restart, scripts/soak.sh).
  engine_.reset();
  engine_ = std::make_unique<RmEngine>(options_, &known);
  fresh_engine_ = true;
}

void CoreStage::feed(const SampleIn& in) {
  if (in.has_time_map) {
    unix_offset_ = in.unix_offset;
    has_time_map_ = true;
  }
  last_t_ = in.sample.t;
  have_t_ = true;
  engine_->push_sample(in.sample, *this);
  PipelineStats::bump(stats_.samples_in);
}

void CoreStage::edge(const ReedEdge& e) {
  if (fresh_engine_) {
    fresh_engine_ = false;
    ReedEdge first = e;
    first.lost_before = 0;
    engine_->push_edge(first, *this);
    return;
  }
  engine_->push_edge(e, *this);
}

void CoreStage::finish() {
  if (holding_) resolve(false);
  engine_->finish(*this);
}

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
